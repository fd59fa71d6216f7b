locstudio_add_library(sensors
  SOURCES
    sensor_log.cpp
    sensor_stream.cpp
    sensor_types.cpp
  DEPS locstudio::core)
