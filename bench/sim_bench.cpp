// Speed of the 2-D simulator. The headline number is the real-time factor of
// the dynamic-corridor preset (14 people, LiDAR 10 Hz x 360 beams, odometry
// and IMU 100 Hz, ground truth 100 Hz): simulated seconds per wall second
// (counter "sim_s_per_s"). The presets' RGB-D camera is switched off here;
// bench/sim_camera_bench.cpp measures the runs with it (and with the dataset
// written to disk).

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/sim/lidar_sim.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

std::string PresetPath(const std::string& name) {
  const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
  const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_SIM_BENCH_SOURCE_DIR;
  return (root / "projects" / name / "scenario.yaml").string();
}

Scenario LoadOrDie(const std::string& name, double duration_s) {
  auto sc = LoadScenarioFile(PresetPath(name));
  if (!sc.ok()) {
    std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
    std::exit(1);
  }
  sc->settings.duration_s = duration_s;
  sc->camera.enabled = false;
  return *sc;
}

void RunPreset(benchmark::State& state, const std::string& name, double duration_s) {
  const Scenario sc = LoadOrDie(name, duration_s);
  std::size_t events = 0;
  for (auto _ : state) {
    auto r = Simulate(sc);
    if (!r.ok()) state.SkipWithError(r.status().ToString().c_str());
    events = r.ok() ? r->log.size() : 0;
    benchmark::DoNotOptimize(events);
  }
  state.counters["sim_s_per_s"] =
      benchmark::Counter(sc.settings.duration_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["events"] = static_cast<double>(events);
}

void BM_DynamicCorridor60s(benchmark::State& state) { RunPreset(state, "dynamic-corridor", 60.0); }
void BM_StaticCorridor60s(benchmark::State& state) { RunPreset(state, "static-corridor", 60.0); }
// The whole office run (its kidnaps need the full 160 s): 1081-beam UST-10LX, 52 walls.
void BM_OfficeKidnap160s(benchmark::State& state) { RunPreset(state, "office-kidnap", 160.0); }

// One 360-beam scan in the dynamic corridor with 14 people in view range.
void BM_LidarScanWithPeople(benchmark::State& state) {
  const Scenario sc = LoadOrDie("dynamic-corridor", 60.0);
  const World world = BuildWorld(sc).value();
  auto people = SimulatePeople(sc.people, world, 60.0, sc.settings.people_step_s, 1).value();
  std::vector<Circle> circles;
  for (const auto& p : people) circles.push_back({p.PositionAt(30.0), p.radius_m});
  LidarSim lidar(sc.lidar, 1);
  const RobotMotion motion = RobotMotion::Plan(sc);
  const Pose2 pose = motion.PoseAt(30.0);
  for (auto _ : state) benchmark::DoNotOptimize(lidar.Scan(0, pose, world, circles));
  state.counters["beams_per_s"] =
      benchmark::Counter(static_cast<double>(sc.lidar.beams), benchmark::Counter::kIsIterationInvariantRate);
}

// Rates per wall second.
BENCHMARK(BM_DynamicCorridor60s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StaticCorridor60s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OfficeKidnap160s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LidarScanWithPeople)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
