locstudio_add_library(reloc
  SOURCES
    keyframe_clusters.cpp
    pose_judgement.cpp
    relocalizer.cpp
    sparse_scan2map.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps locstudio::vision Eigen3::Eigen)
