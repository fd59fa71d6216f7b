locstudio_add_test(pipeline
  SOURCES
    carmen_defaults_test.cpp
    carmen_tracking_test.cpp
    kidnap_test.cpp
    lost_track_test.cpp
    reloc_accuracy_test.cpp
    reloc_kidnap_test.cpp
  DEPS locstudio::pipeline locstudio::io locstudio::mapping locstudio::eval locstudio::sim locstudio::vision
       locstudio::reloc)
