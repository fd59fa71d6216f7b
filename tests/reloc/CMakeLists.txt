locstudio_add_test(reloc
  SOURCES
    keyframe_clusters_test.cpp
    pose_judgement_test.cpp
    reloc_scan_search_test.cpp
    reloc_verdict_test.cpp
    sparse_scan2map_test.cpp
  DEPS locstudio::reloc)
