locstudio_add_library(vision
  SOURCES
    area_resize.cpp
    gabor_bank.cpp
    gist.cpp
    gist_index.cpp
    keyframe_builder.cpp
    keyframe_pnp.cpp
    optical_flow.cpp
    people_counter.cpp
    people_detector.cpp
    rgbd_vo.cpp
    rgbd_vo_opencv.cpp
  DEPS locstudio::core locstudio::sensors locstudio::maps
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_features2d opencv_calib3d opencv_rgbd opencv_video
               opencv_objdetect)
# The row pass of the resize is written for the vectorizer; GCC's -O2 cost
# model ("very cheap") leaves loops with a remainder scalar, -O3's
# ("dynamic") vectorizes them. -O3 rather than -fvect-cost-model, which
# clang (and so clang-tidy in scripts/check-function-size.sh) does not know.
set_source_files_properties(area_resize.cpp PROPERTIES COMPILE_OPTIONS -O3)
