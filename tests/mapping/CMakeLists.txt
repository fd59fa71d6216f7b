locstudio_add_test(mapping
  SOURCES
    log_odds_grid_test.cpp
    grid_mapper_test.cpp
    grid_mapper_intel_test.cpp
    octomap_builder_test.cpp
    map_change_test.cpp
  DEPS locstudio::mapping locstudio::io octomap octomath)

# The OctoMap and the grid against the simulator's true world; the OctoMap
# rendered in the 3-D voxel layer (OSMesa).
locstudio_add_test(mapping_accuracy
  SOURCES map_accuracy_test.cpp
  DEPS locstudio::mapping locstudio::sim locstudio::render locstudio::report locstudio::io)
target_compile_definitions(test_mapping_accuracy PRIVATE LOCSTUDIO_MAPPING_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_test(slam
  SOURCES
    pose_graph_2d_test.cpp
    slam_real_data_test.cpp
  DEPS locstudio::slam locstudio::eval locstudio::io)
