locstudio_add_test(scanmatch
  SOURCES
    scan_points_test.cpp
    match_grid_test.cpp
    lidar_odometry_test.cpp
    lidar_odom_localizer_test.cpp
    lidar_odometry_intel_test.cpp
  DEPS locstudio::scanmatch locstudio::pipeline locstudio::io)
