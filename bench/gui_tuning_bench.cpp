// The studio's tuning loop, end to end without the widgets: a parameter
// change -> the selected LiDAR pipelines re-run over the whole log (in
// parallel, one worker each, as RunManager does) -> metrics (ATE, RMSE at
// GT points) updated. On the dynamic-corridor example project (simulated
// log, 125 s, 1250 scans). Target: <= 1 s wall time per loop.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <thread>

#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

const Workspace& Project() {
  static const Workspace ws = [] {
    auto opened = OpenWorkspace(std::string(LOCSTUDIO_BENCH_SOURCE_DIR) + "/projects/dynamic-corridor",
                                std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry()));
    if (!opened.ok()) {
      std::fprintf(stderr, "%s\n", opened.status().message().c_str());
      std::abort();
    }
    Workspace w = std::move(*opened);
    // Eight GT points along the ground truth, as a user would place them.
    for (int i = 1; i <= 8; ++i) {
      const auto& p = w.ground_truth()[w.ground_truth().size() * static_cast<std::size_t>(i) / 9];
      w.gt_points.push_back({"P" + std::to_string(i), p.stamp, p.pose.translation().x(), p.pose.translation().y(),
                             p.pose.ToPose2().yaw(), true});
    }
    return w;
  }();
  return ws;
}

RunRequest Request(const std::string& pipeline, std::vector<std::string> assignments) {
  const Workspace& ws = Project();
  static const auto map = std::make_shared<const OccupancyGrid>(MaskedMap(ws.map, ws.mask));
  RunRequest r;
  r.session = ws.session;
  r.spec = ws.pipelines()[static_cast<std::size_t>(ws.session->project().FindPipeline(pipeline))];
  for (const std::string& a : assignments) {
    const auto setting = ParseAssignment(a);
    if (setting.ok()) r.spec.Set(setting->section, setting->key, setting->value);
  }
  r.assignments = std::move(assignments);
  r.map = map;
  r.gt_points = ws.gt_points;
  return r;
}

// One loop: the changed value is alternated so every iteration is a real change.
void RunLoop(benchmark::State& state, const std::vector<std::string>& pipelines, const std::string& key,
             const std::vector<std::string>& values) {
  Project();
  std::size_t k = 0;
  double ate = 0.0;
  for (auto _ : state) {
    const std::string value = values[k++ % values.size()];
    std::vector<Expected<RunRecord>> results(pipelines.size(), InvalidArgument("not run"));
    std::vector<std::thread> workers;
    for (std::size_t i = 0; i < pipelines.size(); ++i) {
      std::vector<std::string> a;
      if (key.rfind(pipelines[i] + ".", 0) == 0) a.push_back(key + "=" + value);
      workers.emplace_back([&, i, a] { results[i] = ExecuteRun(Request(pipelines[i], a), {}, {}); });
    }
    for (auto& w : workers) w.join();
    for (auto& r : results) {
      if (!r.ok()) {
        state.SkipWithError(r.status().message().c_str());
        return;
      }
      ate = r->metrics.ate_rmse_m;
    }
    benchmark::DoNotOptimize(ate);
  }
  state.counters["last_ate_m"] = ate;
}

void BM_TuningLoop_AmclAndLidarOdom(benchmark::State& state) {
  RunLoop(state, {"amcl", "lidar_odom"}, "amcl.laser_likelihood_max_dist", {"1.5", "2.0"});
}
void BM_TuningLoop_Amcl(benchmark::State& state) {
  RunLoop(state, {"amcl"}, "amcl.laser_likelihood_max_dist", {"1.5", "2.0"});
}
void BM_TuningLoop_Mcl(benchmark::State& state) { RunLoop(state, {"mcl"}, "mcl.particles", {"400", "500"}); }
void BM_TuningLoop_Emcl2(benchmark::State& state) { RunLoop(state, {"emcl2"}, "emcl2.num_particles", {"400", "500"}); }
void BM_TuningLoop_LidarOdom(benchmark::State& state) {
  RunLoop(state, {"lidar_odom"}, "lidar_odom.min_score", {"0.3", "0.35"});
}

BENCHMARK(BM_TuningLoop_AmclAndLidarOdom)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(7);
BENCHMARK(BM_TuningLoop_Amcl)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);
BENCHMARK(BM_TuningLoop_LidarOdom)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);
BENCHMARK(BM_TuningLoop_Mcl)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);
BENCHMARK(BM_TuningLoop_Emcl2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
