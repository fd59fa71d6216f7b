locstudio_add_library(maps
  SOURCES
    distance_field.cpp
    occupancy_grid.cpp
    raycast.cpp
    # the hybrid map
    keyframe.cpp
    hybrid_map.cpp
  DEPS locstudio::core locstudio::sensors
  PRIVATE_DEPS opencv_core opencv_imgcodecs)
