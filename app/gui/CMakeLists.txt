# app/gui: the locstudio studio executable. The window and its project
# handling are a library so tests/studio can drive the real main window.
add_library(locstudio_gui_app STATIC
  studio_window.cpp
  studio_window_project.cpp
  studio_window_report.cpp
  studio_window_reloc.cpp
  studio_window_study.cpp
  studio_window_layout.cpp
  studio_window_help.cpp
  empty_state_hint.cpp
  recovery_store.cpp
  new_project_dialog.cpp)
add_library(locstudio::gui_app ALIAS locstudio_gui_app)
target_include_directories(locstudio_gui_app PUBLIC ${PROJECT_SOURCE_DIR})
# locstudio::report for the version (ProgramVersion, GitBuildId) About shows.
target_link_libraries(locstudio_gui_app PUBLIC locstudio::studio locstudio::report Qt6::Widgets)
target_compile_definitions(locstudio_gui_app PRIVATE LOCSTUDIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     LOCSTUDIO_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Help > Studio guide shows README.md's studio section, compiled in
# (:/locstudio/README.md) so it works from a build or an install alike.
qt_add_resources(locstudio_gui_app "studio_readme"
  PREFIX /locstudio
  BASE ${PROJECT_SOURCE_DIR}
  FILES ${PROJECT_SOURCE_DIR}/README.md)
set_target_properties(locstudio_gui_app PROPERTIES AUTOMOC ON)
locstudio_apply_warnings(locstudio_gui_app)
locstudio_apply_sanitizers(locstudio_gui_app)

locstudio_add_executable(locstudio_gui OUTPUT_NAME locstudio SOURCES main.cpp DEPS locstudio::gui_app)
