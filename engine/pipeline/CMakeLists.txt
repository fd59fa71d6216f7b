locstudio_add_library(pipeline
  SOURCES
    default_registry.cpp
    registry.cpp
    runner.cpp
    mcl_localizers.cpp
    lidar_odom_localizer.cpp
    lost_track.cpp
    vo_localizer.cpp
    vio_ekf_localizer.cpp
    vacf_localizer.cpp
    vacf_entry.cpp
    reloc_localizer.cpp
    fusion_amcl.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps locstudio::scanmatch locstudio::mcl locstudio::vision
       locstudio::fusion locstudio::reloc)
