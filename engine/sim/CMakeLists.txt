locstudio_add_library(sim
  SOURCES
    synthetic_run.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps)
