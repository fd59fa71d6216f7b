locstudio_add_library(pipeline
  SOURCES
    registry.cpp
    runner.cpp
    mcl_localizers.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps locstudio::mcl)
