// Speed of the visually adaptive consensus filter (Kang & Lee, "Robust
// robot localization with visually adaptive consensus filters in dynamic
// corridor environments", Sec. 3.3):
//  * BM_VacfFilterStep: one step of Algorithm 3 (Eq. 5's consensus on the
//    three inputs, the direction check and Eq. 6) — target <= 50 us;
//  * BM_VacfPipeline/<detector>: the whole "vacf" pipeline (LiDAR odometry,
//    EMCL2, RGB-D VO, optical flow, people counting and the filter) on the
//    first 10 s of the simulated dynamic corridor (30 Hz RGB-D camera,
//    10 Hz LiDAR, 100 Hz odometry and IMU), through a session as the batch
//    tool runs it. Counter real_time_factor = log seconds / wall seconds of
//    the replay (RunTimings); the HOG detector runs on its worker thread
//    at vacf.people.rate_hz. Run with --benchmark_repetitions=3 for medians.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/fusion/vacf.h"
#include "engine/project/session.h"
#include "tests/testing/registry.h"

namespace locstudio {
namespace {

void BM_VacfFilterStep(benchmark::State& state) {
  VacfConfig config;
  VacfFilter filter(config);
  filter.Reset(Pose2(0, 0, 0), 0);
  VacfStepInput in;
  in.people = 2;  // all three inputs
  in.flow_valid = true;
  in.flow_direction = MotionDirection::kForward;
  in.flow_velocity_mps = 1.0;
  Timestamp stamp = 0;
  double x = 0.0;
  for (auto _ : state) {
    stamp += 100'000'000;
    x += (stamp / 100'000'000) % 3 == 0 ? 0.0 : 0.1;  // stuck every third step: Eq. 6 applies
    in.stamp = stamp;
    in.poses = {Pose2(x, 0.01, 0.02), Pose2(x + 0.05, -0.02, 0.0), Pose2(x - 0.1, 0.03, -0.01)};
    VacfStepResult r = filter.Step(in);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_VacfFilterStep);

std::unique_ptr<Session> OpenCorridor(const std::string& detector) {
  const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
  const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_VACF_BENCH_SOURCE_DIR;
  const std::string scenario = (root / "projects" / "dynamic-corridor" / "scenario.yaml").string();
  const std::string text = "name: dynamic-corridor-bench\ninput:\n  simulate: " + scenario +
                           "\n  set: [scenario.duration=10, camera.enabled=true]\nmap:\n  build: ground_truth\n"
                           "pipelines:\n  - {name: vacf, pipeline: vacf, seed: 1, init: gt, params: {vacf: "
                           "{people.detector: " +
                           detector + "}}}\n";
  auto project = Project::Parse(text, "dynamic-corridor/project.yaml", *testing::Registry());
  if (!project.ok()) {
    std::fprintf(stderr, "%s\n", project.status().ToString().c_str());
    std::exit(1);
  }
  auto session = Session::Open(std::move(*project), testing::Registry());
  if (!session.ok()) {
    std::fprintf(stderr, "%s\n", session.status().ToString().c_str());
    std::exit(1);
  }
  return std::move(*session);
}

void BM_VacfPipeline(benchmark::State& state, const std::string& detector) {
  static std::unique_ptr<Session> hog, simulated;
  std::unique_ptr<Session>& session = detector == "hog" ? hog : simulated;
  if (!session) session = OpenCorridor(detector);
  double factor = 0.0, log_s = 0.0;
  for (auto _ : state) {
    auto run = session->RunPipeline(0);
    if (!run.ok()) {
      state.SkipWithError(run.status().ToString().c_str());
      return;
    }
    factor = (*run)->run.timings.real_time_factor;
    log_s = (*run)->run.timings.log_duration_s;
  }
  state.counters["real_time_factor"] = factor;
  state.counters["log_s"] = log_s;
}
BENCHMARK_CAPTURE(BM_VacfPipeline, hog, std::string("hog"))->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_VacfPipeline, simulated, std::string("simulated"))->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
