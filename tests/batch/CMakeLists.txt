locstudio_add_test(batch
  SOURCES batch_cli_test.cpp inputs_cli_test.cpp
  DEPS locstudio::io locstudio::eval locstudio::sim locstudio::mapping locstudio::slam locstudio::vision locstudio::pipeline
       nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(test_batch PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>"
                                              LOCSTUDIO_DEFAULTS_YAML="${PROJECT_BINARY_DIR}/defaults.yaml")
add_dependencies(test_batch locstudio-batch defaults_yaml)

locstudio_add_test(batch_report
  SOURCES report_cli_test.cpp
  DEPS locstudio::core nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch_report PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>"
                                                     LOCSTUDIO_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
add_dependencies(test_batch_report locstudio-batch)

# Kills locstudio-batch's writers at each rename and at random moments
# (about 20 s).
locstudio_add_test(batch_publish_kill
  SOURCES publish_kill_test.cpp
  DEPS locstudio::core nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch_publish_kill PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>"
                                                           LOCSTUDIO_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
add_dependencies(test_batch_publish_kill locstudio-batch)

# build-map --out MAP.lsmap on short simulated logs (about 10 s).
locstudio_add_test(batch_lsmap
  SOURCES build_map_lsmap_test.cpp
  DEPS locstudio::io locstudio::maps)
target_compile_definitions(test_batch_lsmap PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>")
add_dependencies(test_batch_lsmap locstudio-batch)

# build-map --octomap on short simulated logs (about 8 s).
locstudio_add_test(batch_octomap
  SOURCES build_map_octomap_test.cpp
  DEPS locstudio::io locstudio::maps)
target_compile_definitions(test_batch_octomap PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>")
add_dependencies(test_batch_octomap locstudio-batch)

# An .lsmap through info, render, convert and localize (about 15 s).
locstudio_add_test(batch_lsmap_cli
  SOURCES lsmap_cli_test.cpp
  DEPS locstudio::io locstudio::maps nlohmann_json::nlohmann_json)
target_compile_definitions(test_batch_lsmap_cli PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>"
                                                        LOCSTUDIO_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
add_dependencies(test_batch_lsmap_cli locstudio-batch)
