locstudio_add_test(mapping
  SOURCES
    log_odds_grid_test.cpp
    grid_mapper_test.cpp
    grid_mapper_intel_test.cpp
  DEPS locstudio::mapping locstudio::io)
