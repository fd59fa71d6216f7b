# Google Benchmark targets: speed is measured here, never in unit tests.
find_package(benchmark REQUIRED)

function(locstudio_add_benchmark NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(bench_${NAME} ${ARG_SOURCES})
  target_link_libraries(bench_${NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark locstudio::testing)
  set_target_properties(bench_${NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  locstudio_apply_warnings(bench_${NAME})
endfunction()
locstudio_add_benchmark(mcl SOURCES mcl_bench.cpp DEPS locstudio::mcl locstudio::pipeline)
locstudio_add_benchmark(render SOURCES render_bench.cpp DEPS locstudio::render locstudio::io)
locstudio_add_benchmark(sim SOURCES sim_bench.cpp DEPS locstudio::sim)
target_compile_definitions(bench_sim PRIVATE LOCSTUDIO_SIM_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(scanmatch SOURCES scanmatch_bench.cpp DEPS locstudio::scanmatch locstudio::mapping locstudio::pipeline locstudio::io)
locstudio_add_benchmark(slam SOURCES slam_bench.cpp DEPS locstudio::slam locstudio::eval locstudio::io)
if(TARGET locstudio::studio)
  locstudio_add_benchmark(gui_tuning SOURCES gui_tuning_bench.cpp DEPS locstudio::studio locstudio::gui_app Qt6::Test)
  target_compile_definitions(bench_gui_tuning PRIVATE LOCSTUDIO_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  locstudio_add_benchmark(map_view SOURCES map_view_bench.cpp DEPS locstudio::studio)
endif()
locstudio_add_benchmark(sim_camera SOURCES sim_camera_bench.cpp DEPS locstudio::sim locstudio::render locstudio::io)
target_compile_definitions(bench_sim_camera PRIVATE LOCSTUDIO_SIM_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(report SOURCES report_bench.cpp DEPS locstudio::report locstudio::plots)
target_compile_definitions(bench_report PRIVATE LOCSTUDIO_REPORT_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(localize_log SOURCES localize_log_bench.cpp DEPS locstudio::pipeline locstudio::io locstudio::mapping)
target_compile_definitions(bench_localize_log PRIVATE LOCSTUDIO_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(png_deflate SOURCES png_deflate_bench.cpp
                        DEPS locstudio::sim locstudio::render locstudio::io ZLIB::ZLIB PkgConfig::LIBDEFLATE)
target_compile_definitions(bench_png_deflate PRIVATE LOCSTUDIO_PNG_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(evaluation SOURCES evaluation_bench.cpp DEPS locstudio::eval locstudio::io)
locstudio_add_benchmark(gist SOURCES gist_bench.cpp ${PROJECT_SOURCE_DIR}/tests/vision/gist_images.cpp
                        DEPS locstudio::vision opencv_core opencv_imgproc)
locstudio_add_benchmark(lsmap SOURCES lsmap_bench.cpp ${PROJECT_SOURCE_DIR}/tests/maps/lsmap_test_maps.cpp
                        DEPS locstudio::maps)
locstudio_add_benchmark(octomap SOURCES octomap_bench.cpp DEPS locstudio::mapping locstudio::sim locstudio::io)
target_compile_definitions(bench_octomap PRIVATE LOCSTUDIO_OCTOMAP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(vio_ekf SOURCES bench_vio_ekf.cpp DEPS locstudio::fusion)
locstudio_add_benchmark(camera_effects SOURCES camera_effects_bench.cpp
                        DEPS locstudio::sim locstudio::render opencv_core opencv_imgproc)
target_compile_definitions(bench_camera_effects PRIVATE LOCSTUDIO_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(vo SOURCES bench_vo.cpp DEPS locstudio::vision locstudio::sim opencv_core)
target_compile_definitions(bench_vo PRIVATE LOCSTUDIO_VO_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(vision_people SOURCES vision_people_bench.cpp
                        DEPS locstudio::vision locstudio::sim opencv_core opencv_imgproc opencv_videoio)
target_compile_definitions(bench_vision_people PRIVATE LOCSTUDIO_VISION_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
locstudio_add_benchmark(vacf SOURCES vacf_bench.cpp DEPS locstudio::fusion locstudio::project)
target_compile_definitions(bench_vacf PRIVATE LOCSTUDIO_VACF_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The map-change layer's whole-log pass on a simulated dynamic corridor.
locstudio_add_benchmark(map_change SOURCES map_change_bench.cpp DEPS locstudio::mapping locstudio::sim locstudio::io)
target_compile_definitions(bench_map_change PRIVATE LOCSTUDIO_MAP_CHANGE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Relocalization from the keyframe library (office world, 391 and 2 000 keyframes).
locstudio_add_benchmark(reloc SOURCES bench_reloc.cpp
                        DEPS locstudio::reloc locstudio::vision locstudio::sim locstudio::io locstudio::maps)
target_compile_definitions(bench_reloc PRIVATE LOCSTUDIO_RELOC_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A parameter study's own cost against the same runs made directly.
locstudio_add_benchmark(study SOURCES study_bench.cpp DEPS locstudio::study locstudio::project)
target_compile_definitions(bench_study PRIVATE LOCSTUDIO_STUDY_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
