# locstudio::studio — the GUI's docks and views (Qt 6 Widgets, OpenGL
# widgets, Charts) over the engine. Qt-free helpers (workspace, run_job,
# map_tools, scene_composer, run_compare, seed_group) sit beside the widgets that use them.
locstudio_add_library(studio
  SOURCES
    workspace.cpp
    workspace_save.cpp
    batch_command.cpp
    keyframes.cpp
    run_job.cpp
    run_compare.cpp
    seed_group.cpp
    report_export.cpp
    map_tools.cpp
    scene_composer.cpp
    map_document.cpp
    run_manager.cpp
    map_view.cpp
    gt_points_model.cpp
    gt_points_panel.cpp
    parameter_panel.cpp
    runs_model.cpp
    compare_dialog.cpp
    runs_view.cpp
    timeline_widget.cpp
    consensus_lane.cpp
    reloc_lane.cpp
    reloc_explainer.cpp
    reloc_map_crop.cpp
    study_view.cpp
    analysis_cache.cpp
    plots_panel.cpp
    camera_panel.cpp
    keyframe_browser.cpp
    layers_panel.cpp
  DEPS
    locstudio::project locstudio::pipeline locstudio::eval locstudio::io locstudio::sim locstudio::render locstudio::report locstudio::plots
    locstudio::vision locstudio::study
    Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts
  PRIVATE_DEPS yaml-cpp)
set_target_properties(locstudio_studio PROPERTIES AUTOMOC ON)

# The tool icons of resources/icons as Qt resources (:/icons/<name>.svg;
# drawn by Qt's SVG icon engine).
qt_add_resources(locstudio_studio "studio_icons"
  PREFIX /
  BASE ${PROJECT_SOURCE_DIR}/resources
  FILES
    ${PROJECT_SOURCE_DIR}/resources/icons/pan.svg
    ${PROJECT_SOURCE_DIR}/resources/icons/brush.svg
    ${PROJECT_SOURCE_DIR}/resources/icons/line.svg
    ${PROJECT_SOURCE_DIR}/resources/icons/rect.svg
    ${PROJECT_SOURCE_DIR}/resources/icons/gt_point.svg)
