locstudio_add_executable(locstudio-batch
  SOURCES
    main.cpp
    convert_command.cpp
    defaults_command.cpp
    evaluate_command.cpp
    example_command.cpp
    info_command.cpp
    output.cpp
  DEPS locstudio::io locstudio::eval locstudio::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(locstudio-batch PRIVATE LOCSTUDIO_VERSION="${PROJECT_VERSION}")

# The generated defaults.yaml: every config field table with its defaults,
# units, ranges and descriptions.
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/defaults.yaml
  COMMAND locstudio-batch defaults --out ${PROJECT_BINARY_DIR}/defaults.yaml
  DEPENDS locstudio-batch
  COMMENT "Generating defaults.yaml")
add_custom_target(defaults_yaml ALL DEPENDS ${PROJECT_BINARY_DIR}/defaults.yaml)
