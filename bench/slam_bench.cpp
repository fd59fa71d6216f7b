// Speed of locstudio's 2-D LiDAR SLAM (engine/mapping/slam/slam.h) on real
// logs, from their raw odometry, with the default slam parameters:
//
//   BM_Slam/intel, BM_Slam/aces, BM_Slam/freiburg_079: RunSlam over the
//     CARMEN "-corrected" log (skipped without LOCSTUDIO_DATA_DIR data).
//     Counters: real_time_factor (log duration / processing time; the
//     target is >= 20 on intel), loop_closures, ate_rmse_m (SE(2)-aligned,
//     against the log's corrected poses), and the time split front_end_s,
//     loop_closure_s, optimization_s.
//
// One iteration each (a run is seconds): --benchmark_filter=BM_Slam/intel

#include <string>

#include <benchmark/benchmark.h>

#include "engine/eval/evaluation.h"
#include "engine/io/format.h"
#include "engine/mapping/slam/slam.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

void BM_Slam(benchmark::State& state, const std::string& name) {
  const std::string relative = "carmen/" + name + "-corrected.log.gz";
  std::string why;
  if (!testing::DataAvailable(relative, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  // A CARMEN log is read once and held (engine/io/format.h), so the run
  // measures the SLAM, not the gzip reader.
  auto source = OpenLogSource(testing::DataPath(relative).string());
  if (!source.ok()) {
    state.SkipWithError(source.status().ToString().c_str());
    return;
  }
  auto reference = GroundTruthTrajectory(**source);
  if (!reference.ok()) {
    state.SkipWithError(reference.status().ToString().c_str());
    return;
  }
  const SlamConfig config;
  SlamResult last;
  for (auto _ : state) {
    auto result = RunSlam(**source, config);
    if (!result.ok()) {
      state.SkipWithError(result.status().ToString().c_str());
      return;
    }
    last = std::move(*result);
    benchmark::DoNotOptimize(last.trajectory.size());
  }
  EvaluationConfig eval;
  eval.align = "se2";
  auto ate = ComputeAte(*reference, last.trajectory, eval);
  state.counters["ate_rmse_m"] = ate.ok() ? ate->translation_m.rmse : -1.0;
  state.counters["real_time_factor"] = last.total_s > 0.0 ? last.log_duration_s / last.total_s : 0.0;
  state.counters["loop_closures"] = static_cast<double>(last.loop_closures);
  state.counters["scans"] = static_cast<double>(last.scans);
  state.counters["front_end_s"] = last.front_end_s;
  state.counters["loop_closure_s"] = last.loop_closure_s;
  state.counters["optimization_s"] = last.optimization_s;
}

BENCHMARK_CAPTURE(BM_Slam, intel, std::string("intel"))->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Slam, aces, std::string("aces"))->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Slam, freiburg_079, std::string("freiburg-079"))->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
