locstudio_add_library(fusion
  SOURCES
    vacf.cpp
    vio_ekf.cpp
    vio_ekf_config.cpp
  DEPS locstudio::core Eigen3::Eigen)
