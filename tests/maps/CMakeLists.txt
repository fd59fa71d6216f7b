locstudio_add_test(maps
  SOURCES
    distance_field_test.cpp
    raycast_test.cpp
  DEPS locstudio::maps)
