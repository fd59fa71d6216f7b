locstudio_add_test(sim
  SOURCES synthetic_run_test.cpp
  DEPS locstudio::sim)
