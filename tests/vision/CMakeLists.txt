locstudio_add_test(vision
  SOURCES
    area_resize_test.cpp
    gabor_bank_test.cpp
    gist_images.cpp
    gist_reference_test.cpp
    gist_test.cpp
    gist_index_test.cpp
    keyframe_pnp_test.cpp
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
# HOG people detection on OpenCV's pedestrian video (opencv-doc) against
# hand-labelled frames (tests/data/vtest_people.csv).
locstudio_add_test(vision_hog SOURCES hog_vtest_test.cpp
                   DEPS locstudio::vision opencv_core opencv_imgproc opencv_videoio opencv_imgcodecs)
target_compile_definitions(test_vision_hog PRIVATE LOCSTUDIO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# HOG (people 2-8 m in front) and the optical-flow direction (driving,
# backing up, turning) on the simulator's camera frames (OSMesa).
locstudio_add_test(vision_hog_sim SOURCES hog_sim_test.cpp flow_sim_test.cpp
                   DEPS locstudio::vision locstudio::sim opencv_core opencv_imgproc opencv_imgcodecs)
