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
