locstudio_add_library(maps
  SOURCES
    distance_field.cpp
    occupancy_grid.cpp
    raycast.cpp
  DEPS locstudio::core locstudio::sensors)
