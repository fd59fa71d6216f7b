locstudio_add_executable(locstudio-batch
  SOURCES
    main.cpp
    build_map_command.cpp
    localize_command.cpp
    lsmap_export.cpp
    progress_bar.cpp
    simulate_command.cpp
    convert_command.cpp
    defaults_command.cpp
    evaluate_command.cpp
    example_command.cpp
    info_command.cpp
    interrupt.cpp
    output.cpp
    report_command.cpp
    render_command.cpp
    study_command.cpp
  DEPS locstudio::io locstudio::eval locstudio::sim locstudio::mapping locstudio::slam locstudio::vision locstudio::pipeline locstudio::project locstudio::report locstudio::study locstudio::plots Qt6::Widgets CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(locstudio-batch PRIVATE LOCSTUDIO_VERSION="${PROJECT_VERSION}")
# CLI11 inlines std::string code that GCC 12 flags as a possible null
# dereference (a false positive inside libstdc++).
target_compile_options(locstudio-batch PRIVATE -Wno-null-dereference)

# The generated defaults.yaml: every config field table with its defaults,
# units, ranges and descriptions.
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/defaults.yaml
  COMMAND locstudio-batch defaults --out ${PROJECT_BINARY_DIR}/defaults.yaml
  DEPENDS locstudio-batch
  COMMENT "Generating defaults.yaml")
add_custom_target(defaults_yaml ALL DEPENDS ${PROJECT_BINARY_DIR}/defaults.yaml)
