locstudio_add_library(mapping
  SOURCES
    grid_mapper.cpp
    log_odds_grid.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps)
