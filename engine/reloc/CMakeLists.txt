locstudio_add_library(reloc
  SOURCES
    keyframe_clusters.cpp
    pose_judgement.cpp
    sparse_scan2map.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps Eigen3::Eigen)
