locstudio_add_test(vision
  SOURCES
    area_resize_test.cpp
    gabor_bank_test.cpp
    gist_images.cpp
    gist_reference_test.cpp
    gist_test.cpp
    gist_index_test.cpp
  DEPS locstudio::vision opencv_core opencv_imgproc)
