// The parameter study's own cost (engine/study/study_runner.h): what a study
// adds to the runs it makes — planning (the run keys, the log's hash),
// the rows appended as each run ends, the manifest rewritten after every
// run, results.csv — measured against the same runs made directly.
//  * BM_SessionRuns (the baseline): the session opened once and the
//    study's N points run one after the other through Session::Run, as a
//    hand-written loop over the engine would;
//  * BM_StudyRuns: RunStudy over the same N points with --jobs 1 into a
//    fresh folder (nothing to resume), the session opened by the study.
// Both use a 20 s simulated dynamic corridor (camera off) and AMCL with
// 500-2000 particles, the runs of the bundled study at a tenth of its
// length. overhead = BM_StudyRuns / BM_SessionRuns - 1; the target is
// <= 5 %. Run with --benchmark_repetitions=5 for medians: the two
// run in one invocation (add --benchmark_enable_random_interleaving=true to alternate them), so a busy machine slows
// both.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/project/session.h"
#include "engine/study/study_file.h"
#include "engine/study/study_points.h"
#include "engine/study/study_runner.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

constexpr int kPoints = 12;

template <typename T>
T OrExit(Expected<T> value, const char* what) {
  if (!value.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, value.status().ToString().c_str());
    std::exit(1);
  }
  return std::move(*value);
}

struct Fixture {
  testing::TempDir dir;
  Study study;
  std::vector<StudyPoint> points;
  Project project;

  Fixture() {
    const std::string scenario =
        (std::filesystem::path(LOCSTUDIO_STUDY_BENCH_SOURCE_DIR) / "projects/dynamic-corridor/scenario.yaml").string();
    testing::WriteText(dir.File("project.yaml"),
                       "schema_version: 1\nname: bench\ninput:\n  simulate: " + scenario +
                           "\n  set: [scenario.duration=20]\nmap: {build: world}\nground_truth_points: {every: 5}\n"
                           "pipelines:\n  - {name: amcl, pipeline: amcl, seed: 1, init: gt}\n");
    testing::WriteText(dir.File("study.yaml"),
                       "schema_version: 1\nname: bench\nproject: project.yaml\npipelines: [amcl]\n"
                       "set: [camera.enabled=false]\nsampling: {method: lhs, points: " +
                           std::to_string(kPoints) +
                           ", seed: 1}\nparameters:\n  amcl.laser_z_hit: {range: [0.5, 0.99]}\n"
                           "  amcl.max_particles: {range: [500, 2000]}\nseeds: [1]\n"
                           "metrics: [ate, cpu_per_update]\n"
                           "objectives: [{metric: ate}, {metric: cpu_per_update}]\n");
    study = OrExit(LoadStudy(dir.File("study.yaml"), *testing::Registry()), "study");
    points = OrExit(MakeStudyPoints(study), "points");
    project = OrExit(Project::Load(dir.File("project.yaml"), *testing::Registry()), "project");
  }
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

void BM_SessionRuns(benchmark::State& state) {
  Fixture& f = Shared();
  for (auto _ : state) {
    const PreparedRun first =
        OrExit(PrepareStudyRun(f.project, "amcl", f.points.front(), 1, f.study.input_set), "prepare");
    auto session = OrExit(Session::Open(first.project, testing::Registry(), {.stream_log = true}), "open");
    for (const StudyPoint& point : f.points) {
      const PreparedRun run = OrExit(PrepareStudyRun(f.project, "amcl", point, 1, f.study.input_set), "prepare");
      auto result = session->Run(run.spec);
      if (!result.ok()) state.SkipWithError(result.status().ToString().c_str());
      benchmark::DoNotOptimize(result);
    }
  }
  state.counters["runs"] = kPoints;
}

void BM_StudyRuns(benchmark::State& state) {
  Fixture& f = Shared();
  int iteration = 0;
  double overhead_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const std::string out = f.dir.File("out" + std::to_string(iteration++));
    auto summary = RunStudy(f.study, testing::Registry(), {.out_dir = out, .jobs = 1});
    if (!summary.ok() || summary->ran != static_cast<std::size_t>(kPoints)) {
      state.SkipWithError(summary.ok() ? "not every run ran" : summary.status().ToString().c_str());
      break;
    }
    overhead_s += summary->overhead_s;
    wall_s += summary->wall_s;
    state.PauseTiming();
    std::filesystem::remove_all(out);
    state.ResumeTiming();
  }
  state.counters["runs"] = kPoints;
  // The study's own account (manifest.json's overhead_s over wall_s).
  state.counters["own_overhead_share"] = wall_s > 0.0 ? overhead_s / wall_s : 0.0;
}

BENCHMARK(BM_SessionRuns)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_StudyRuns)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
