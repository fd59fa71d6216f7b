# app/gui: the locstudio studio executable. The window and its project
# handling are a library so tests/studio can drive the real main window.
add_library(locstudio_gui_app STATIC
  studio_window.cpp
  studio_window_project.cpp
  studio_window_report.cpp
  studio_window_layout.cpp
  empty_state_hint.cpp
  recovery_store.cpp
  new_project_dialog.cpp)
add_library(locstudio::gui_app ALIAS locstudio_gui_app)
target_include_directories(locstudio_gui_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(locstudio_gui_app PUBLIC locstudio::studio Qt6::Widgets)
target_compile_definitions(locstudio_gui_app PRIVATE LOCSTUDIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(locstudio_gui_app PROPERTIES AUTOMOC ON)
locstudio_apply_warnings(locstudio_gui_app)
locstudio_apply_sanitizers(locstudio_gui_app)

locstudio_add_executable(locstudio_gui OUTPUT_NAME locstudio SOURCES main.cpp DEPS locstudio::gui_app)
