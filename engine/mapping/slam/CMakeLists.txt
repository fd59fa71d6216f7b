find_package(Ceres REQUIRED)
locstudio_add_library(slam
  SOURCES
    loop_closer.cpp
    pose_graph_2d.cpp
    slam.cpp
    slam_config.cpp
  DEPS locstudio::core locstudio::sensors locstudio::mapping locstudio::scanmatch
  PRIVATE_DEPS Ceres::ceres)
