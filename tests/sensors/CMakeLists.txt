locstudio_add_test(sensors
  SOURCES sensor_log_test.cpp
  DEPS locstudio::sensors locstudio::maps)
