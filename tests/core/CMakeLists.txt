locstudio_add_test(core
  SOURCES
    config_test.cpp
    pose_test.cpp
    time_test.cpp
    trajectory_test.cpp
    status_test.cpp
    yaml_emit_test.cpp
    yaml_text_edit_test.cpp
  DEPS locstudio::core yaml-cpp)
