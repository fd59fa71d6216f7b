locstudio_add_library(eval
  SOURCES
    association.cpp
    alignment.cpp
    evaluation.cpp
    rpe.cpp
    tum_compat.cpp
    gt_points.cpp
    nearest_pass.cpp
    eval_report.cpp
    odometry_check.cpp
    error_map.cpp
    kidnap_eval.cpp
  DEPS locstudio::core locstudio::sensors
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
