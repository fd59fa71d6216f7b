# Studio tests: GoogleTest driving the real widgets. Tests that need OpenGL
# (the map view, the main window) run under Xvfb (xvfb-run, installed by
# scripts/install-deps.sh); pure-widget tests on the offscreen platform.
function(locstudio_add_studio_test NAME)
  cmake_parse_arguments(ARG "XVFB" "" "SOURCES;DEPS" ${ARGN})
  set(target test_studio_${NAME})
  add_executable(${target} ${ARG_SOURCES} studio_test_main.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} Qt6::Test GTest::gtest locstudio::testing)
  target_compile_definitions(${target} PRIVATE LOCSTUDIO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  locstudio_apply_warnings(${target})
  locstudio_apply_sanitizers(${target})
  if(ARG_XVFB)
    find_program(XVFB_RUN xvfb-run)
    if(NOT XVFB_RUN)
      message(WARNING "xvfb-run not found: ${target} is not registered (run scripts/install-deps.sh)")
      return()
    endif()
    add_test(NAME studio_${NAME} COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:${target}>)
    set_tests_properties(studio_${NAME} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;LOCSTUDIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                         LABELS "studio;gui" TIMEOUT 600)
  else()
    add_test(NAME studio_${NAME} COMMAND ${target})
    set_tests_properties(studio_${NAME} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen;LOCSTUDIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                         LABELS "studio" TIMEOUT 300)
  endif()
endfunction()

locstudio_add_studio_test(map_document SOURCES map_document_test.cpp DEPS locstudio::studio)
locstudio_add_studio_test(parameter_panel SOURCES parameter_panel_test.cpp DEPS locstudio::studio)
locstudio_add_studio_test(layers_panel SOURCES layers_panel_test.cpp DEPS locstudio::studio)
# The camera dock's feature overlay and the timeline's health lane.
locstudio_add_studio_test(visual_health SOURCES visual_health_test.cpp DEPS locstudio::studio)
# The timeline's consensus lane and the camera dock's people boxes and flow arrows (VACF).
locstudio_add_studio_test(consensus_lane SOURCES consensus_lane_test.cpp DEPS locstudio::studio)
locstudio_add_studio_test(run_manager SOURCES run_manager_test.cpp DEPS locstudio::studio)
locstudio_add_studio_test(renderer_paths XVFB SOURCES renderer_paths_test.cpp DEPS locstudio::studio)
locstudio_add_studio_test(window XVFB SOURCES studio_window_test.cpp DEPS locstudio::gui_app)
locstudio_add_studio_test(model SOURCES studio_model_test.cpp DEPS locstudio::studio)
# The studio's model against the real batch tool on the same projects.
locstudio_add_studio_test(one_run_path SOURCES one_run_path_test.cpp DEPS locstudio::studio nlohmann_json::nlohmann_json)
target_compile_definitions(test_studio_one_run_path PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>")
add_dependencies(test_studio_one_run_path locstudio-batch)
# The keyframe browser on a library built from a simulated loop.
locstudio_add_studio_test(keyframe_browser XVFB SOURCES keyframe_browser_test.cpp DEPS locstudio::studio locstudio::vision)
# The main window on a real hybrid map: keyframe markers, browser, retrieval, the OctoMap in 3-D.
locstudio_add_studio_test(hybrid_map XVFB SOURCES studio_hybrid_map_test.cpp DEPS locstudio::gui_app locstudio::mapping locstudio::vision)
locstudio_add_studio_test(recovery_store SOURCES recovery_store_test.cpp DEPS locstudio::gui_app)
# No OpenGL from the platform, no display: the map view on OSMesa and the
# real executable on the offscreen / minimal platforms.
locstudio_add_studio_test(headless SOURCES headless_studio_test.cpp DEPS locstudio::studio)
target_compile_definitions(test_studio_headless PRIVATE LOCSTUDIO_GUI="$<TARGET_FILE:locstudio_gui>")
add_dependencies(test_studio_headless locstudio_gui)
locstudio_add_studio_test(features XVFB SOURCES studio_features_test.cpp DEPS locstudio::gui_app)
# The camera dock's features and the health lane of a visual run in the main window.
locstudio_add_studio_test(visual XVFB SOURCES studio_visual_test.cpp DEPS locstudio::gui_app)
# The error heat map and map-change layers toggled in the layers panel.
locstudio_add_studio_test(layers XVFB SOURCES studio_layers_test.cpp DEPS locstudio::gui_app)
# The crowd-aware lane and the camera dock's boxes and flow on a real vacf run.
locstudio_add_studio_test(vacf XVFB SOURCES studio_vacf_test.cpp DEPS locstudio::gui_app)
# Save without a project, Ctrl+Y, the clean state after undo, the run
# colours, and the real executable's stderr line for a project it cannot open.
locstudio_add_studio_test(edit_actions XVFB SOURCES studio_edit_actions_test.cpp DEPS locstudio::gui_app)
target_compile_definitions(test_studio_edit_actions PRIVATE LOCSTUDIO_GUI="$<TARGET_FILE:locstudio_gui>")
add_dependencies(test_studio_edit_actions locstudio_gui)

# Save never overwrites silently: the project-change dialog declined and
# confirmed, parameter edits as unsaved edits, the nav2 params export.
locstudio_add_studio_test(save XVFB SOURCES studio_save_test.cpp DEPS locstudio::gui_app)
# Save of a project on an .lsmap map through the main window: into the .lsmap, undo as ever.
locstudio_add_studio_test(lsmap_save XVFB SOURCES studio_lsmap_save_test.cpp
                          ${PROJECT_SOURCE_DIR}/tests/maps/lsmap_test_maps.cpp DEPS locstudio::gui_app locstudio::maps)

# Not a test: saves screenshots of the main window's docks (see the file).
add_executable(studio_screenshots studio_screenshots.cpp)
target_link_libraries(studio_screenshots PRIVATE locstudio::gui_app Qt6::Test)
set_target_properties(studio_screenshots PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
locstudio_apply_warnings(studio_screenshots)
# The studio's Save killed after each rename (forked child): the project
# opens as the old or the new version.
locstudio_add_studio_test(workspace_save SOURCES workspace_save_test.cpp DEPS locstudio::studio)
# The studio's Save of a project on an .lsmap map: edits go back into it.
locstudio_add_studio_test(workspace_lsmap SOURCES workspace_lsmap_test.cpp ${PROJECT_SOURCE_DIR}/tests/maps/lsmap_test_maps.cpp
                          DEPS locstudio::studio locstudio::maps)
# The pinned baseline, Δ and parameter-diff columns, the map edit a run
# used, re-runs drawn while comparing, Compare… by value, runs over seeds.
locstudio_add_studio_test(compare XVFB SOURCES studio_compare_test.cpp DEPS locstudio::gui_app)

# File > Export report…: the shown runs as they stand, the points as edited.
locstudio_add_studio_test(report_export XVFB SOURCES studio_report_export_test.cpp
                          DEPS locstudio::gui_app nlohmann_json::nlohmann_json)

# GT points timed from the nearest pass of the ground truth or a run, far
# points flagged, the runs table's recompute marker, heading drags.
locstudio_add_studio_test(gt_points XVFB SOURCES studio_gt_points_test.cpp DEPS locstudio::gui_app)

# Dock proportions across a resize, View > Reset layout, the Help menu,
# the empty-state hint, the parameter panel's columns in view.
locstudio_add_studio_test(layout XVFB SOURCES studio_layout_test.cpp DEPS locstudio::gui_app)
target_compile_definitions(test_studio_layout PRIVATE LOCSTUDIO_BATCH="$<TARGET_FILE:locstudio-batch>"
                                                      LOCSTUDIO_TEST_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_dependencies(test_studio_layout locstudio-batch)

# A whole tuning session: open, tune, paint, place, compare, save, quit, reopen.
locstudio_add_studio_test(tuning_session XVFB SOURCES studio_tuning_session_test.cpp DEPS locstudio::gui_app)

# The relocalization lane of the timeline and the explainer it opens: on
# the widgets, and in the main window on an amcl_reloc run over an .lsmap.
locstudio_add_studio_test(reloc_explainer XVFB SOURCES reloc_explainer_test.cpp
                          ${PROJECT_SOURCE_DIR}/tests/maps/lsmap_test_maps.cpp DEPS locstudio::gui_app locstudio::maps)

# The study view: a study folder's Pareto plot; a chosen point loaded into
# the parameter panel and run live.
locstudio_add_studio_test(study_view XVFB SOURCES study_view_test.cpp DEPS locstudio::gui_app)
