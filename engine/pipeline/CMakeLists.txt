locstudio_add_library(pipeline
  SOURCES
    registry.cpp
    runner.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps)
