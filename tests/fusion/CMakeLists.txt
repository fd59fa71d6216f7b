locstudio_add_test(fusion
  SOURCES
    vacf_test.cpp
    vacf_localizer_test.cpp
    vio_ekf_test.cpp
    vio_ekf_localizer_test.cpp
  DEPS locstudio::fusion locstudio::pipeline)
