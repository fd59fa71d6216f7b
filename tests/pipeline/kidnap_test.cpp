// Kidnapped robot on the simulated office (projects/office-kidnap, three
// teleports per run without odometry knowing), 20 seeds: AMCL with
// random-particle injection and EMCL2 with expansion resetting must notice
// the teleport and converge again. The office is six identical rooms off a
// straight hallway (the north ones the mirror images of the south ones), so
// to a 2-D LiDAR most poses have look-alikes: a filter that re-converges
// lands either on the true pose or on one of its images (shifted by whole
// rooms along the hallway, or mirrored across it). Both count as
// re-converged, but a look-alike is still the wrong place: a share of the
// runs must end on the true pose (the last 2 s of estimates within
// tolerance of it). The test prints how many recoveries were the true pose,
// and the recovery times.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSeeds = 20;
// Recovered: within 0.3 m and 10 degrees for 2 s in a row.
constexpr double kPosTol = 0.3, kYawTol = 10 * kDeg, kHoldS = 2.0;

struct Recovery {
  bool recovered = false;  // stable again, on the true pose or a look-alike
  bool true_pose = false;  // ... on the true pose
  double seconds = 0.0;
};

// The office's look-alike poses of `p`: shifted by -2..2 rooms (8 m) along
// the hallway, optionally mirrored across its axis y = 8 m. The first image
// is `p` itself.
std::vector<Pose2> LookAlikes(const Pose2& p) {
  std::vector<Pose2> out = {p};
  for (int mirror = 0; mirror < 2; ++mirror) {
    for (int rooms = -2; rooms <= 2; ++rooms) {
      if (mirror == 0 && rooms == 0) continue;
      const double y = mirror ? 16.0 - p.y() : p.y();
      const double yaw = mirror ? -p.yaw() : p.yaw();
      out.emplace_back(p.x() + 8.0 * rooms, y, yaw);
    }
  }
  return out;
}

// Index of the look-alike of `truth` that `est` is within tolerance of, or -1.
int MatchingImage(const Pose2& est, const Pose2& truth) {
  const std::vector<Pose2> images = LookAlikes(truth);
  for (std::size_t i = 0; i < images.size(); ++i) {
    if ((est.translation() - images[i].translation()).norm() < kPosTol &&
        std::abs(AngleDiff(est.yaw(), images[i].yaw())) < kYawTol) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

// For each kidnap, the time from the teleport to the first estimate that
// is back within tolerance and stays there for kHoldS (before the next
// kidnap or the end of the log).
std::vector<Recovery> Recoveries(const RunResult& run, const Trajectory& gt, const std::vector<KidnapEvent>& kidnaps) {
  std::vector<Recovery> out;
  for (std::size_t k = 0; k < kidnaps.size(); ++k) {
    const Timestamp t0 = kidnaps[k].stamp;
    const Timestamp t_end = k + 1 < kidnaps.size() ? kidnaps[k + 1].stamp : run.trajectory.poses().back().stamp;
    Recovery r;
    int image = -1;  // the look-alike matched since good_since
    Timestamp good_since = 0;
    for (const auto& s : run.trajectory.poses()) {
      if (s.stamp <= t0 || s.stamp > t_end) continue;
      const int now = MatchingImage(s.pose.ToPose2(), gt.At(s.stamp)->ToPose2());
      if (now < 0) {
        image = -1;
        continue;
      }
      if (now != image) good_since = s.stamp;
      image = now;
      if (StampToSeconds(s.stamp - good_since) >= kHoldS) {
        r.recovered = true;
        r.true_pose = image == 0;
        r.seconds = StampToSeconds(good_since - t0);
        break;
      }
    }
    out.push_back(r);
  }
  return out;
}

// Whether the run's estimates of its last kHoldS are all within tolerance
// of the true pose (not of a look-alike).
bool EndsOnTheTruePose(const RunResult& run, const Trajectory& gt) {
  const auto& poses = run.trajectory.poses();
  if (poses.empty()) return false;
  const Timestamp end = poses.back().stamp;
  for (auto it = poses.rbegin(); it != poses.rend() && StampToSeconds(end - it->stamp) <= kHoldS; ++it) {
    if (MatchingImage(it->pose.ToPose2(), gt.At(it->stamp)->ToPose2()) != 0) return false;
  }
  return true;
}

struct Filter {
  const char* pipeline;
  std::vector<std::string> overrides;
  // Bounds: measured over the 20 seeds, AMCL re-converges after 95 % of
  // the kidnaps (median 16.0 s; 19 of 57 on the true pose) and 8 runs end
  // on the true pose; EMCL2 78 % (median 6.3 s; 15 of 47) and 15 runs.
  double min_success;   // share of all kidnaps re-converged
  double max_median_s;  // median recovery time
  double min_true_end;  // share of the runs that end on the true pose
};

class KidnapTest : public ::testing::TestWithParam<Filter> {};

TEST_P(KidnapTest, RecoversFromEveryTeleportOverTwentySeeds) {
  const Filter f = GetParam();
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");  // set by locstudio_add_test
  ASSERT_NE(source_dir, nullptr);
  auto scenario = LoadScenarioFile(std::string(source_dir) + "/projects/office-kidnap/scenario.yaml");
  ASSERT_TRUE(scenario.ok()) << scenario.status().ToString();
  scenario->camera.enabled = false;  // LiDAR and odometry are all the filters use
  const LocalizerRegistry registry = MakeDefaultRegistry();
  std::vector<double> times;
  int total = 0, recovered = 0, true_pose = 0, lost_runs = 0, true_end = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Scenario s = *scenario;
    s.settings.seed = seed;
    auto sim = Simulate(s);
    ASSERT_TRUE(sim.ok()) << sim.status().ToString();
    ASSERT_EQ(sim->kidnaps.size(), 3u);
    const Trajectory gt = GroundTruthTrajectory(sim->log);
    auto factory = registry.MakeFactory(f.pipeline);
    ASSERT_TRUE(factory.ok());
    std::vector<ConfigView> views = (*factory)->Parameters();
    for (const auto& o : f.overrides) ASSERT_TRUE(ApplyOverride(o, views).ok()) << o;
    auto localizer = (*factory)->Create(std::make_shared<const OccupancyGrid>(sim->world_grid), seed);
    ASSERT_TRUE(localizer.ok()) << localizer.status().ToString();
    auto run = RunLocalizer(sim->log, **localizer, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp));
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    bool all = true;
    for (const Recovery& r : Recoveries(*run, gt, sim->kidnaps)) {
      ++total;
      if (r.recovered) {
        ++recovered;
        if (r.true_pose) ++true_pose;
        times.push_back(r.seconds);
      } else {
        all = false;
      }
    }
    if (!all) ++lost_runs;
    if (EndsOnTheTruePose(*run, gt)) ++true_end;
  }
  std::sort(times.begin(), times.end());
  const double median = times.empty() ? std::nan("") : times[times.size() / 2];
  const double p90 = times.empty() ? std::nan("") : times[std::min(times.size() - 1, times.size() * 9 / 10)];
  const double success = static_cast<double>(recovered) / total;
  std::printf(
      "%s: re-converged after %d/%d kidnaps (%.0f %%; %d on the true pose, %d on a look-alike room), %d of "
      "%d runs missed one, %d ended on the true pose; recovery median %.1f s, p90 %.1f s, max %.1f s\n",
      f.pipeline, recovered, total, 100.0 * success, true_pose, recovered - true_pose, lost_runs, kSeeds, true_end,
      median, p90, times.empty() ? std::nan("") : times.back());
  EXPECT_GE(success, f.min_success);
  EXPECT_LE(median, f.max_median_s);
  EXPECT_GE(static_cast<double>(true_end) / kSeeds, f.min_true_end);
}

INSTANTIATE_TEST_SUITE_P(Filters, KidnapTest,
                         ::testing::Values(Filter{"amcl",
                                                  {"amcl.recovery_alpha_slow=0.001", "amcl.recovery_alpha_fast=0.1",
                                                   "amcl.laser_model_type=likelihood_field_prob", "amcl.alpha1=0.05",
                                                   "amcl.alpha2=0.05", "amcl.alpha3=0.05", "amcl.alpha4=0.05"},
                                                  0.75,
                                                  20.0,
                                                  0.3},
                                           // 90 of the 1081 beams.
                                           Filter{"emcl2", {"emcl2.scan_increment=12"}, 0.7, 20.0, 0.6}),
                         [](const auto& test_info) { return std::string(test_info.param.pipeline); });

}  // namespace
}  // namespace locstudio
