locstudio_add_test(render
  SOURCES
    view_test.cpp
    scene_builder_test.cpp
    renderer_pixel_test.cpp
    renderer_golden_test.cpp
    resources_test.cpp
  DEPS locstudio::render locstudio::io locstudio::resources)
target_compile_definitions(test_render PRIVATE LOCSTUDIO_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
                                               LOCSTUDIO_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
locstudio_add_test(render_camera
  SOURCES camera_renderer_test.cpp
  DEPS locstudio::render opencv_core opencv_imgproc opencv_features2d)
