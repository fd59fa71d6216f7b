locstudio_add_test(core
  SOURCES
    config_test.cpp
    pose_test.cpp
    time_test.cpp
    trajectory_test.cpp
    status_test.cpp
  DEPS locstudio::core)
