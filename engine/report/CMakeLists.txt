# engine/report: the HTML report of a project run. Plots are PlotSpecs drawn
# by the PlotRenderer the caller hands in (engine/plot; no Qt here); map
# renders through engine/render (OSMesa).
# The build's git id (manifest.cpp's GitBuildId), refreshed at every build:
# run keys (--reuse, study resume) include it, so a build at another commit
# never takes an older build's runs for its own.
add_custom_target(locstudio_git_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_id.h
          -P ${PROJECT_SOURCE_DIR}/cmake/LocstudioGitId.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_id.h
  COMMENT "git id")
locstudio_add_library(report
  SOURCES
    metrics.cpp
    run_store.cpp
    manifest.cpp
    map_scene.cpp
    analysis_layers.cpp
    octomap_render.cpp
    report_plots.cpp
    report_html.cpp
    report.cpp
    seed_table.cpp
    reloc_explain.cpp
    reloc_store.cpp
    report_reloc.cpp
    kidnap_table.cpp
  DEPS locstudio::project locstudio::render locstudio::plot
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
add_dependencies(locstudio_report locstudio_git_id)
target_include_directories(locstudio_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_source_files_properties(manifest.cpp PROPERTIES COMPILE_DEFINITIONS "LOCSTUDIO_VERSION=\"${PROJECT_VERSION}\"")
