locstudio_add_test(study
  SOURCES study_file_test.cpp study_runner_test.cpp
  DEPS locstudio::study)
target_compile_definitions(test_study PRIVATE LOCSTUDIO_STUDY_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The study report's plots are drawn by the Qt Charts renderer, as
# locstudio-batch draws them; the test main makes the offscreen QApplication.
locstudio_add_test(study_report
  SOURCES study_analysis_test.cpp ../testing/qt_test_main.cpp
  DEPS locstudio::study locstudio::plots)
target_compile_definitions(test_study_report PRIVATE LOCSTUDIO_STUDY_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The GNU parallel and Slurm examples and a kill, through locstudio-batch.
add_test(NAME study_scripts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_scripts_test.sh $<TARGET_FILE:locstudio-batch> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_scripts PROPERTIES TIMEOUT 600 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
