# The plots are drawn by the Qt Charts renderer, as locstudio-batch draws
# them; the test main makes the offscreen QApplication.
locstudio_add_test(report
  SOURCES report_test.cpp report_parts_test.cpp report_real_data_test.cpp seed_table_test.cpp reloc_report_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/maps/lsmap_test_maps.cpp ../testing/qt_test_main.cpp
  DEPS locstudio::report locstudio::pipeline locstudio::plots locstudio::maps nlohmann_json::nlohmann_json)
target_compile_definitions(test_report PRIVATE LOCSTUDIO_REPORT_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

locstudio_add_test(report_store_kill
  SOURCES store_kill_test.cpp
  DEPS locstudio::report locstudio::project)
