# engine/study: parameter studies (study.yaml): points by grid, list, random
# or Latin hypercube, runs over projects and seeds through Session (the one
# run path), resumable rows, shards and their merge. Uses engine/report for
# the program's version and build id (manifest.h).
locstudio_add_library(study
  SOURCES
    study_file.cpp
    study_points.cpp
    study_rows.cpp
    study_runner.cpp
    study_run_key.cpp
    study_merge.cpp
    study_analysis.cpp
    study_report.cpp
  DEPS locstudio::project locstudio::report locstudio::plot
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)
