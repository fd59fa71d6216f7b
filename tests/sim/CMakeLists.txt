locstudio_add_test(sim
  SOURCES synthetic_run_test.cpp
    scenario_test.cpp
    robot_motion_test.cpp
    lidar_sim_test.cpp
    odometry_sim_test.cpp
    imu_sim_test.cpp
    simulator_test.cpp
    presets_test.cpp
    native_roundtrip_test.cpp
    camera_sim_test.cpp
    camera_effects_test.cpp
    simulate_stream_test.cpp
    camera_cover_test.cpp
  DEPS locstudio::sim locstudio::io)
target_compile_definitions(test_sim PRIVATE LOCSTUDIO_SIM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
