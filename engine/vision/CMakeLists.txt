locstudio_add_library(vision
  SOURCES
    gabor_bank.cpp
    gist.cpp
    gist_index.cpp
  DEPS locstudio::core locstudio::sensors
  PRIVATE_DEPS opencv_core opencv_imgproc)
