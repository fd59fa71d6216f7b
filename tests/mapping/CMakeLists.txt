locstudio_add_test(mapping
  SOURCES
    log_odds_grid_test.cpp
    grid_mapper_test.cpp
    grid_mapper_intel_test.cpp
  DEPS locstudio::mapping locstudio::io)
locstudio_add_test(slam
  SOURCES
    pose_graph_2d_test.cpp
    slam_real_data_test.cpp
  DEPS locstudio::slam locstudio::eval locstudio::io)
