locstudio_add_library(sim
  SOURCES
    synthetic_run.cpp
    # 2-D simulator: scenario -> world, motion, people, sensors -> SensorLog
    scenario.cpp
    scenario_yaml.cpp
    world.cpp
    motion_plan.cpp
    robot_motion.cpp
    people.cpp
    lidar_sim.cpp
    odometry_sim.cpp
    imu_sim.cpp
    sensor_streams.cpp
    simulator.cpp
    camera_sim.cpp
    camera_effects.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps locstudio::render
  PRIVATE_DEPS yaml-cpp)
