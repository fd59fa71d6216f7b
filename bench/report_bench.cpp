// The full report of the default project (README's main command):
// projects/dynamic-corridor/project.yaml simulated, mapped from ground
// truth, four LiDAR pipelines run, maps rendered, plots drawn, files
// written. And the same with --reuse (everything but the runs).
//
//   bench_report --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <QtWidgets/QApplication>
#include <benchmark/benchmark.h>

#include <filesystem>

#include "engine/report/report.h"
#include "tests/testing/qt_plots.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

const std::string kProject = std::string(LOCSTUDIO_REPORT_BENCH_SOURCE_DIR) + "/projects/dynamic-corridor/project.yaml";

void BM_FullReportDynamicCorridor(benchmark::State& state) {
  testing::TempDir dir;
  ReportRequest request;
  request.out_dir = dir.File("report");
  ReportTimings last;
  for (auto _ : state) {
    auto summary = WriteProjectReport(kProject, testing::Registry(), testing::PlotRenderer(), request);
    if (!summary.ok()) {
      state.SkipWithError(summary.status().ToString().c_str());
      return;
    }
    last = summary->timings;
  }
  state.counters["open_s"] = last.open_s;
  state.counters["runs_s"] = last.runs_s;
  state.counters["maps_s"] = last.render_s;
  state.counters["plots_s"] = last.plots_s;
}
BENCHMARK(BM_FullReportDynamicCorridor)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_ReusedReportDynamicCorridor(benchmark::State& state) {
  testing::TempDir dir;
  ReportRequest request;
  request.out_dir = dir.File("report");
  if (!WriteProjectReport(kProject, testing::Registry(), testing::PlotRenderer(), request).ok()) {
    state.SkipWithError("first report failed");
    return;
  }
  request.reuse = true;
  for (auto _ : state) {
    auto summary = WriteProjectReport(kProject, testing::Registry(), testing::PlotRenderer(), request);
    if (!summary.ok() || summary->runs_reused != 4) {
      state.SkipWithError("reuse failed");
      return;
    }
  }
}
BENCHMARK(BM_ReusedReportDynamicCorridor)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace locstudio

// The plots need a QApplication, made here as locstudio-batch's main makes it.
int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  int qt_argc = 1;
  char* qt_argv[] = {argv[0], nullptr};
  QApplication app(qt_argc, qt_argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
