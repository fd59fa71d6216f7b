locstudio_add_library(mapping
  SOURCES
    grid_mapper.cpp
    log_odds_grid.cpp
    map_change.cpp
    # PCL and OctoMap: only this file includes them
    octomap_builder.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps
  PRIVATE_DEPS octomap octomath pcl_common pcl_filters)
