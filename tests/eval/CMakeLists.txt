locstudio_add_test(eval
  SOURCES
    association_test.cpp
    alignment_test.cpp
    evaluation_test.cpp
    rpe_test.cpp
    gt_points_test.cpp
    nearest_pass_test.cpp
    eval_report_test.cpp
    tum_reference_test.cpp
    odometry_check_test.cpp
    error_map_test.cpp
    kidnap_eval_test.cpp
  DEPS locstudio::eval locstudio::io nlohmann_json::nlohmann_json)
