// Speed of the MCL family's measurement updates (Google Benchmark).
// Target: the likelihood-field update of 5000 particles x 180 beams under
// 2 ms on one core.
//
//   build-*/bench/bench_mcl --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "engine/mcl/amcl.h"
#include "engine/mcl/emcl2.h"
#include "engine/mcl/likelihood_field_model.h"
#include "engine/mcl/mcl.h"
#include "maps/raycast.h"

namespace locstudio {
namespace {

// A 40 m x 30 m floor at 5 cm (800 x 600 cells) with walls, rooms and pillars.
std::shared_ptr<const OccupancyGrid> Floor() {
  static const auto grid = [] {
    auto g = std::make_shared<OccupancyGrid>(800, 600, 0.05, Pose2(), OccupancyGrid::kFree);
    auto rect = [&](int x0, int x1, int y0, int y1) {
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) g->Set(x, y, OccupancyGrid::kOccupied);
      }
    };
    rect(0, 800, 0, 2);
    rect(0, 800, 598, 600);
    rect(0, 2, 0, 600);
    rect(798, 800, 0, 600);
    for (int k = 1; k < 5; ++k) rect(k * 160, k * 160 + 2, 0, 220);        // rooms along the bottom
    rect(0, 700, 300, 302);                                                // corridor wall
    for (int k = 0; k < 8; ++k) rect(60 + k * 90, 70 + k * 90, 420, 430);  // pillars
    return std::shared_ptr<const OccupancyGrid>(g);
  }();
  return grid;
}

const Pose2 kTruth(12.0, 10.0, 0.3);

LaserScan Scan(int beams) {
  LaserScan s;
  s.angle_min_rad = static_cast<float>(-M_PI / 2);
  s.angle_increment_rad = static_cast<float>(M_PI / (beams - 1));
  s.range_min_m = 0.05f;
  s.range_max_m = 30.0f;
  s.T_base_laser = Pose2(0.2, 0.0, 0.0);
  const Pose2 T_map_laser = kTruth * s.T_base_laser;
  for (int i = 0; i < beams; ++i) {
    s.ranges_m.push_back(static_cast<float>(
        CastRay(*Floor(), T_map_laser.translation(),
                T_map_laser.yaw() + static_cast<double>(s.AngleOf(static_cast<std::size_t>(i))), 30.0)));
  }
  return s;
}

std::vector<PoseSample> Cloud(std::size_t n) {
  Rng rng(1);
  std::vector<PoseSample> p;
  SampleGaussianCloud(kTruth, Eigen::Vector3d(0.3 * 0.3, 0.3 * 0.3, 0.1 * 0.1).asDiagonal(), n, rng, &p);
  return p;
}

void BM_LikelihoodFieldWeigh(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  LaserModelConfig c;
  c.max_beams = static_cast<int>(state.range(1));
  LikelihoodFieldModel model(*Floor(), c);
  model.SetScan(Scan(181));
  std::vector<PoseSample> particles = Cloud(n);
  for (auto _ : state) {
    for (auto& p : particles) p.weight = 1.0;
    benchmark::DoNotOptimize(model.Weigh(particles));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0) * state.range(1));
}
BENCHMARK(BM_LikelihoodFieldWeigh)->Args({5000, 180})->Args({2000, 60})->Unit(benchmark::kMillisecond);

void BM_BeamModelWeigh(benchmark::State& state) {
  LaserModelConfig c;
  c.laser_model_type = LaserModelType::kBeam;
  c.max_beams = 60;
  auto model = MakeLaserModel(*Floor(), c);
  model->SetScan(Scan(181));
  std::vector<PoseSample> particles = Cloud(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(model->Weigh(particles));
}
BENCHMARK(BM_BeamModelWeigh)->Arg(500)->Unit(benchmark::kMillisecond);

// Full filter updates (motion, measurement, resampling, estimate) with a
// small motion every iteration.
template <typename Filter, typename Config>
void RunUpdates(benchmark::State& state, const Config& config, int beams) {
  auto filter = Filter::Create(Floor(), config, 1);
  if (!filter.ok()) {
    state.SkipWithError(filter.status().ToString().c_str());
    return;
  }
  (*filter)->SetPose(kTruth, Eigen::Vector3d(0.3 * 0.3, 0.3 * 0.3, 0.1 * 0.1).asDiagonal());
  const LaserScan scan = Scan(beams);
  for (auto _ : state) benchmark::DoNotOptimize((*filter)->Update(Pose2(0.01, 0.0, 0.001), scan));
}

void BM_MclUpdate(benchmark::State& state) {
  MclConfig c;
  c.particles = 5000;
  c.max_beams = 180;
  c.update_min_d = c.update_min_a = 0.0;
  c.resample_ess_ratio = 1.0;
  RunUpdates<Mcl>(state, c, 181);
}
BENCHMARK(BM_MclUpdate)->Unit(benchmark::kMillisecond);

void BM_AmclUpdate(benchmark::State& state) {
  AmclConfig c;
  c.min_particles = 5000;  // keep 5000 so that the figure compares with MCL's
  c.max_particles = 5000;
  c.max_beams = 180;
  c.update_min_d = c.update_min_a = 0.0;
  c.recovery_alpha_slow = 0.001;
  c.recovery_alpha_fast = 0.1;
  RunUpdates<Amcl>(state, c, 181);
}
BENCHMARK(BM_AmclUpdate)->Unit(benchmark::kMillisecond);

void BM_Emcl2Update(benchmark::State& state) {
  Emcl2Config c;  // 1000 particles, every beam, non-penetration alpha
  RunUpdates<Emcl2>(state, c, 181);
}
BENCHMARK(BM_Emcl2Update)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
