locstudio_add_test(vision
  SOURCES
    area_resize_test.cpp
    gabor_bank_test.cpp
    gist_images.cpp
    gist_reference_test.cpp
    gist_test.cpp
    gist_index_test.cpp
  DEPS locstudio::vision opencv_core opencv_imgproc)
# Retrieval on simulated loops (the camera rendered through OSMesa).
locstudio_add_test(vision_retrieval SOURCES gist_retrieval_loop_test.cpp DEPS locstudio::vision locstudio::sim)
target_compile_definitions(test_vision_retrieval PRIVATE LOCSTUDIO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The keyframe library of a simulated log, checked against the world's walls.
locstudio_add_test(vision_keyframes SOURCES keyframe_builder_test.cpp DEPS locstudio::vision locstudio::sim)
target_compile_definitions(test_vision_keyframes PRIVATE LOCSTUDIO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# RGB-D visual odometry on simulator frames (OSMesa) and its pipelines.
locstudio_add_test(vision_vo SOURCES rgbd_vo_test.cpp DEPS locstudio::vision locstudio::sim locstudio::pipeline)
# Optical-flow direction (VACF Algorithm 1) on synthetic flow fields, and
# people counting (Algorithm 2): NMS, the simulated detector, the counter's
# schedule.
locstudio_add_test(vision_flow SOURCES optical_flow_test.cpp people_counter_test.cpp
                   DEPS locstudio::vision opencv_core opencv_imgproc)
