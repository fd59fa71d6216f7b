locstudio_add_library(scanmatch
  SOURCES
    correlative_scan_matcher.cpp
    lidar_odometry.cpp
    match_grid.cpp
    pose_refiner.cpp
    scan_points.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps locstudio::mapping)
