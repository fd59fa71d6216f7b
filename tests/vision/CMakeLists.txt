locstudio_add_test(vision
  SOURCES
    gabor_bank_test.cpp
  DEPS locstudio::vision)
