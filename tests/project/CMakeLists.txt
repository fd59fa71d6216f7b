locstudio_add_test(project
  SOURCES project_test.cpp session_test.cpp parameter_sets_test.cpp project_save_test.cpp project_edit_test.cpp session_tour_test.cpp
  DEPS locstudio::project locstudio::io)
target_compile_definitions(test_project PRIVATE LOCSTUDIO_PROJECT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A project on an .lsmap map: reading, precedence, saving into it, killed saves.
locstudio_add_test(project_lsmap
  SOURCES session_lsmap_test.cpp ${PROJECT_SOURCE_DIR}/tests/maps/lsmap_test_maps.cpp
  DEPS locstudio::project locstudio::io locstudio::maps)
target_compile_definitions(test_project_lsmap PRIVATE LOCSTUDIO_PROJECT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The visual pipelines on the presets made for them (RGB-TOF paper, Sec. 5):
# the EKF against VO alone on fast-textureless, ours against OpenCV's on
# the static corridor.
locstudio_add_test(visual_presets
  SOURCES visual_presets_test.cpp
  DEPS locstudio::project locstudio::report)
target_compile_definitions(test_visual_presets PRIVATE LOCSTUDIO_PROJECT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The VACF pipeline (Kang & Lee, Sec. 3): its parameters, and a short cut of
# the dynamic corridor judged at ground-truth points against its inputs.
locstudio_add_test(vacf_pipeline
  SOURCES vacf_pipeline_test.cpp
  DEPS locstudio::project)
target_compile_definitions(test_vacf_pipeline PRIVATE LOCSTUDIO_PROJECT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The map-change layer on the dynamic corridor: its doors and carts found, its people not.
locstudio_add_test(map_change_preset
  SOURCES map_change_preset_test.cpp
  DEPS locstudio::project locstudio::io)
target_compile_definitions(test_map_change_preset PRIVATE LOCSTUDIO_PROJECT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
