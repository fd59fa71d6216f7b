// Speed of the VO + IMU EKF (engine/fusion/vio_ekf.h; RGB-TOF paper, Sec. 4).
//
//   BM_VioEkfPredict: one Predict(dt) of the 15-state filter (Eq. 31).
//   BM_VioEkfVoUpdate: one VO update with Table I's 12 components (Eq. 32,
//     Joseph form).
//   BM_VioEkfImuUpdate: one gyro update (3 components).
// Each iteration starts from the same filter (a copy of it, ~0.1 us, is part
// of the time).
// Target: an update <= 20 us.
//
// Medians: --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <vector>

#include <benchmark/benchmark.h>

#include "engine/core/rng.h"
#include "engine/fusion/vio_ekf.h"

namespace locstudio {
namespace {

struct Setup {
  VioEkfConfig config;
  VioEkf ekf{ProcessNoiseOf(config), false};
  StateMask vo = *ParseStateMask(config.vo_mask, "vo_mask");
  StateMask imu = *ParseStateMask(config.imu_mask, "imu_mask");
  VioEkf::Covariance R_vo = VoCovarianceOf(config);
  VioEkf::Covariance R_imu = ImuCovarianceOf(config);

  Setup() {
    VioEkf::State x0 = VioEkf::State::Zero();
    x0(VioEkf::kVx) = 0.5;
    x0(VioEkf::kVYaw) = 0.2;
    ekf.Reset(x0, InitialCovarianceOf(config));
  }
};

// Measurements near the state, so the filter stays in a steady regime.
VioEkf::State Near(const VioEkf::State& x, Rng& rng) {
  VioEkf::State z = x;
  for (int i = 0; i < kEkfStateSize; ++i) z(i) += rng.Gaussian(0.0, 0.01);
  return z;
}

void BM_VioEkfPredict(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    VioEkf ekf = s.ekf;  // the same state every time, as for the updates
    ekf.Predict(0.01);
    benchmark::DoNotOptimize(ekf.covariance().data());
  }
}
BENCHMARK(BM_VioEkfPredict)->Unit(benchmark::kMicrosecond);

void BM_VioEkfVoUpdate(benchmark::State& state) {
  Setup s;
  Rng rng(1);
  std::vector<VioEkf::State> z;
  for (int i = 0; i < 64; ++i) z.push_back(Near(s.ekf.state(), rng));
  std::size_t k = 0;
  for (auto _ : state) {
    VioEkf ekf = s.ekf;  // the same prior every time (a 15x15 copy, ~0.1 us)
    const EkfUpdateResult r = ekf.Update(z[k++ % z.size()], s.vo, s.R_vo);
    benchmark::DoNotOptimize(r.nis);
  }
}
BENCHMARK(BM_VioEkfVoUpdate)->Unit(benchmark::kMicrosecond);

void BM_VioEkfImuUpdate(benchmark::State& state) {
  Setup s;
  Rng rng(2);
  std::vector<VioEkf::State> z;
  for (int i = 0; i < 64; ++i) z.push_back(Near(s.ekf.state(), rng));
  std::size_t k = 0;
  for (auto _ : state) {
    VioEkf ekf = s.ekf;  // the same prior every time (a 15x15 copy, ~0.1 us)
    const EkfUpdateResult r = ekf.Update(z[k++ % z.size()], s.imu, s.R_imu);
    benchmark::DoNotOptimize(r.nis);
  }
}
BENCHMARK(BM_VioEkfImuUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
