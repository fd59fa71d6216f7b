locstudio_add_library(maps
  SOURCES
    occupancy_grid.cpp
  DEPS locstudio::core locstudio::sensors)
