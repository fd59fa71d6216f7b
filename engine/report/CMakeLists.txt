# engine/report: the HTML report of a project run. Plots are PlotSpecs drawn
# by the PlotRenderer the caller hands in (engine/plot; no Qt here); map
# renders through engine/render (OSMesa).
find_package(Git QUIET)
set(LOCSTUDIO_GIT_ID "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE LOCSTUDIO_GIT_ID OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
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
set_source_files_properties(manifest.cpp PROPERTIES COMPILE_DEFINITIONS
  "LOCSTUDIO_VERSION=\"${PROJECT_VERSION}\";LOCSTUDIO_GIT_ID=\"${LOCSTUDIO_GIT_ID}\"")
