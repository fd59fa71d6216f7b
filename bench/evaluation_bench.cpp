// The evaluation of a long trajectory: association, SE(3) alignment, ATE and
// RPE over 1 s, on the TUM fr2/desk ground truth (20 957 poses) against
// itself moved by a rigid transform and a small wobble, so every pose pairs.
// Needs tum/ under $LOCSTUDIO_DATA_DIR (default ../shared/data); skips with a
// message without it. The whole `locstudio-batch evaluate` process, start-up
// included, is timed by bench/time_evaluate.py.
//
//   build/bench/bench_evaluation --benchmark_repetitions=5

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "engine/eval/evaluation.h"
#include "engine/io/format.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

constexpr const char* kGroundTruth = "tum/groundtruth/rgbd_dataset_freiburg2_desk-groundtruth.txt";

// The ground truth seen from a frame rotated 30 degrees and shifted, with a
// 1 cm wobble: an estimate that associates pose for pose.
Trajectory MovedCopy(const Trajectory& gt) {
  const Pose3 T(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ())),
                Eigen::Vector3d(1.0, -2.0, 0.5));
  Trajectory est;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const double k = static_cast<double>(i);
    const Eigen::Vector3d wobble(0.01 * std::sin(0.1 * k), 0.01 * std::cos(0.07 * k), 0.005 * std::sin(0.03 * k));
    Pose3 p = T * gt[i].pose;
    p = Pose3(p.rotation(), p.translation() + wobble);
    est.Add(gt[i].stamp, p);
  }
  return est;
}

void BM_EvaluateFr2Desk(benchmark::State& state) {
  std::string why;
  if (!testing::DataAvailable(kGroundTruth, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  auto gt = LoadTrajectory(testing::DataPath(kGroundTruth).string());
  if (!gt.ok()) {
    state.SkipWithError(gt.status().ToString().c_str());
    return;
  }
  const Trajectory est = MovedCopy(*gt);
  EvaluationConfig config;  // se3, RPE over 1 s
  for (auto _ : state) {
    auto result = Evaluate(*gt, est, config);
    if (!result.ok()) {
      state.SkipWithError(result.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(result->ate.translation_m.rmse);
  }
  state.counters["poses"] = static_cast<double>(gt->size());
}
BENCHMARK(BM_EvaluateFr2Desk)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
