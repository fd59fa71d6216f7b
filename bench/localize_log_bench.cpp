// Whole-log replays: the CPU time of a localizer over an entire real log
// (the number the studio's live tuning waits for), and its real-time factor.
// Needs the CARMEN logs under $LOCSTUDIO_DATA_DIR (default ../shared/data);
// skips with a message without them.
//
//   build/bench/bench_localize_log --benchmark_repetitions=5

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct Loaded {
  SensorLog log;
  Trajectory gt;
  std::shared_ptr<const OccupancyGrid> map;
  std::string error;
};

const Loaded& Load(const std::string& rel) {
  static std::map<std::string, Loaded> cache;
  auto it = cache.find(rel);
  if (it != cache.end()) return it->second;
  Loaded& l = cache[rel];
  auto log = LoadSensorLog(testing::DataPath(rel));
  if (!log.ok()) {
    l.error = log.status().ToString();
    return l;
  }
  l.log = std::move(log).value();
  l.gt = GroundTruthTrajectory(l.log);
  auto map = BuildGridMap(l.log, l.gt, GridMapperConfig{});
  if (!map.ok()) {
    l.error = map.status().ToString();
    return l;
  }
  l.map = std::make_shared<const OccupancyGrid>(std::move(map->grid));
  return l;
}

// Args: pipeline index (0 mcl, 1 amcl, 2 emcl2), particle count.
void BM_IntelWholeLog(benchmark::State& state) {
  static const char* kPipelines[] = {"mcl", "amcl", "emcl2"};
  const std::string pipeline = kPipelines[state.range(0)];
  const int particles = static_cast<int>(state.range(1));
  const Loaded& data = Load("carmen/intel-corrected.log.gz");
  if (!data.error.empty()) {
    state.SkipWithError(("intel log: " + data.error).c_str());
    return;
  }
  const LocalizerRegistry registry = MakeDefaultRegistry();
  auto factory = registry.MakeFactory(pipeline);
  std::vector<ConfigView> views = (*factory)->Parameters();
  const std::string params = std::string(LOCSTUDIO_BENCH_SOURCE_DIR) + "/projects/carmen/params.yaml";
  if (Status s = LoadConfigYamlFile(params, views, true); !s.ok()) {
    state.SkipWithError(s.ToString().c_str());
    return;
  }
  const std::string n = std::to_string(particles);
  const std::string set = pipeline == "mcl"    ? "mcl.particles=" + n
                          : pipeline == "amcl" ? "amcl.max_particles=" + n
                                               : "emcl2.num_particles=" + n;
  if (Status s = ApplyOverride(set, views); !s.ok()) {
    state.SkipWithError(s.ToString().c_str());
    return;
  }
  const InitialPose initial = InitialPose::At(data.gt[0].pose.ToPose2(), data.gt[0].stamp);
  double log_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    auto localizer = (*factory)->Create(data.map, 1);
    auto run = RunLocalizer(data.log, **localizer, initial);
    benchmark::DoNotOptimize(run);
    if (!run.ok()) {
      state.SkipWithError(run.status().ToString().c_str());
      return;
    }
    log_s = run->timings.log_duration_s;
    wall_s += run->timings.total_s;
  }
  state.counters["scans"] = static_cast<double>(data.log.Count(SensorKind::kLaserScan));
  state.counters["real_time_factor"] = log_s * static_cast<double>(state.iterations()) / wall_s;
}
BENCHMARK(BM_IntelWholeLog)
    ->ArgNames({"pipeline", "particles"})
    ->Args({0, 2000})
    ->Args({1, 2000})
    ->Args({2, 2000})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
