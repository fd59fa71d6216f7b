#include "engine/mcl/emcl2.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/rng.h"
#include "engine/mcl/emcl2_scan_model.h"
#include "maps/raycast.h"
#include "tests/mcl/synthetic_world.h"

namespace locstudio {
namespace {

using testing::MakeRoomGrid;
using testing::SimOptions;
using testing::SimulateScan;

TEST(Emcl2ScanModelTest, FieldIsOneOnObstaclesAndZeroBeyondTheMaxDistance) {
  const auto grid = MakeRoomGrid();
  const Emcl2ScanModel model(*grid, 0.2);
  EXPECT_FLOAT_EQ(model.Value(4.05, 1.0), 1.0f);   // inside the wall from the bottom
  EXPECT_NEAR(model.Value(4.225, 1.025), 1.0 - 0.15 / 0.2, 1e-6);  // 3 cells right of its face cell
  EXPECT_FLOAT_EQ(model.Value(5.0, 1.0), 0.0f);
  EXPECT_FLOAT_EQ(model.Value(-50.0, 1.0), 0.0f);  // off the map
}

// A 0.1 m thick wall across x = 2 m, free space on both sides, and a scan
// of 91 beams over +-45 deg from the origin, all ending on the wall.
struct WallScene {
  OccupancyGrid grid{100, 200, 0.05, Pose2(-1.0, -5.0, 0.0), OccupancyGrid::kFree};
  LaserScan scan;
  WallScene() {
    for (int iy = 0; iy < grid.height(); ++iy) {
      for (int ix = 60; ix < 62; ++ix) grid.Set(ix, iy, OccupancyGrid::kOccupied);  // x in [2.0, 2.1)
    }
    scan.angle_min_rad = static_cast<float>(-M_PI / 4);
    scan.angle_increment_rad = static_cast<float>(M_PI / 180);
    scan.range_max_m = 10.0f;
    for (int i = 0; i < 91; ++i) {
      scan.ranges_m.push_back(static_cast<float>(CastRay(grid, {0.0, 0.0}, scan.AngleOf(i), 10.0)));
    }
  }
};

TEST(Emcl2ScanModelTest, WallConflictDetectsPenetrationAndSensorResetPullsBack) {
  const WallScene w;
  Emcl2ScanModel model(w.grid, 0.2);
  ASSERT_EQ(model.SetScan(w.scan, 0, 0, 1), 91u);
  Pose2 at_truth;
  EXPECT_FALSE(model.WallConflict(&at_truth, 0.1, true, false));
  EXPECT_GT(model.Likelihood(Pose2()), 0.7 * 91);  // endpoints on the face (1.0) or just before it (0.75)
  // 0.4 m too far forward: the readings run through the wall into the open.
  const Pose2 wrong(0.4, 0.0, 0.0);
  EXPECT_LT(model.Likelihood(wrong), 0.2 * 91);
  Pose2 kept = wrong;
  EXPECT_TRUE(model.WallConflict(&kept, 0.1, false, false));
  EXPECT_EQ(kept.x(), wrong.x());
  // 0.1 rad of consecutive penetrating beams is six beams of 1 deg; a
  // threshold wider than the scan never fires.
  EXPECT_FALSE(model.WallConflict(&kept, 2.0, false, false));
  for (const bool reverse : {false, true}) {
    Pose2 reset = wrong;
    EXPECT_TRUE(model.WallConflict(&reset, 0.1, true, reverse));
    // Dragged back along the run's beams (so also sideways, along the wall,
    // where the scan cannot tell): the readings end on the wall again.
    EXPECT_LT(std::abs(reset.x()), 0.1) << reverse;
    EXPECT_LT(std::abs(reset.yaw()), 0.1) << reverse;
    EXPECT_GT(model.Likelihood(reset), 0.6 * 91) << reverse;
    EXPECT_FALSE(model.WallConflict(&reset, 0.1, false, reverse)) << reverse;
  }
  // Too close is not a penetration (the wall is just missing from the scan).
  Pose2 back(-0.4, 0.0, 0.0);
  EXPECT_FALSE(model.WallConflict(&back, 0.1, true, false));
}

// emcl2's wall conflict (Particle::wallConflict, isPenetrating,
// sensorReset) walked the plain way: every sample one cell apart along every
// valid beam, in scan order or reversed, read through the public field
// value; with sensor_reset, *T is moved as emcl2 moves it. The laser is at
// the base.
bool ReferenceWallConflict(const Emcl2ScanModel& model, const OccupancyGrid& grid, const LaserScan& scan, Pose2* T,
                           double range_threshold, bool sensor_reset = false, bool reverse = false) {
  const double res = grid.resolution();
  const std::size_t n = scan.ranges_m.size();
  int run = 0;
  double r1 = 0, a1 = 0, h1x = 0, h1y = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = reverse ? n - 1 - k : k;
    const double r = static_cast<double>(scan.ranges_m[i]);
    if (!(r > static_cast<double>(scan.range_min_m) && r < static_cast<double>(scan.range_max_m))) continue;
    const double a = T->yaw() + static_cast<double>(scan.AngleOf(static_cast<int>(i)));
    bool hit = false, penetrating = false;
    double hx = 0, hy = 0;
    for (double d = 1.0; d < r / res && !penetrating; d += 1.0) {
      const double x = T->x() + d * res * std::cos(a), y = T->y() + d * res * std::sin(a);
      const float v = model.Value(x, y);
      if (!hit && v > 0.99f) {
        hit = true;
        hx = x;
        hy = y;
      } else if (hit && v == 0.0f) {
        penetrating = true;
      }
    }
    if (penetrating) {
      if (run == 0) {
        r1 = r;
        a1 = a;
        h1x = hx;
        h1y = hy;
      }
      ++run;
    } else {
      run = 0;
    }
    if (run > 0 && run * std::abs(static_cast<double>(scan.angle_increment_rad)) >= range_threshold) {
      if (sensor_reset) {
        const double p1x = T->x() + r1 * std::cos(a1), p1y = T->y() + r1 * std::sin(a1);
        const double p2x = T->x() + r * std::cos(a), p2y = T->y() + r * std::sin(a);
        const double dtheta = std::atan2(p2y - p1y, p2x - p1x) - std::atan2(hy - h1y, hx - h1x);
        *T = Pose2(T->x() + 0.5 * (h1x + hx) - 0.5 * (p1x + p2x), T->y() + 0.5 * (h1y + hy) - 0.5 * (p1y + p2y),
                   T->yaw() - dtheta);
      }
      return true;
    }
  }
  return false;
}

TEST(Emcl2ScanModelTest, SkippingRayWalkAgreesWithTheCellByCellWalk) {
  // The model skips samples that cannot change a beam's verdict; on poses
  // around the truth (right, near, through walls and off the map) it must
  // give the verdict of the plain walk every time.
  const auto grid = MakeRoomGrid();
  SimOptions o;
  o.T_base_laser = Pose2();
  const Pose2 truth(2.5, 1.5, 0.3);
  const LaserScan scan = SimulateScan(*grid, truth, o, 3);
  for (const double max_dist : {0.2, 0.5}) {
    Emcl2ScanModel model(*grid, max_dist);
    ASSERT_GT(model.SetScan(scan, 0, 0, 1), 200u);
    Rng rng(11);
    int conflicts = 0;
    for (int k = 0; k < 400; ++k) {
      const double spread = k < 150 ? 0.03 : (k < 300 ? 0.1 : 1.0);
      Pose2 p(truth.x() + rng.Gaussian(0, spread), truth.y() + rng.Gaussian(0, spread),
              truth.yaw() + rng.Gaussian(0, 0.3 * spread));
      Pose2 unmoved = p;
      const bool expected = ReferenceWallConflict(model, *grid, scan, &unmoved, 0.1);
      Pose2 q = p;
      EXPECT_EQ(model.WallConflict(&q, 0.1, false, false), expected) << max_dist << " " << p.x() << " " << p.y();
      conflicts += expected ? 1 : 0;
      // The sensor reset picks the same run (the first to span the
      // threshold, in either walking order) and moves the pose the same way;
      // also for a run of a single beam and for one wider than most runs.
      for (const double threshold : {0.0, 0.1, 0.3}) {
        for (const bool reverse : {false, true}) {
          Pose2 want = p, got = p;
          const bool w = ReferenceWallConflict(model, *grid, scan, &want, threshold, true, reverse);
          ASSERT_EQ(model.WallConflict(&got, threshold, true, reverse), w) << threshold << " " << reverse << " " << k;
          EXPECT_NEAR(got.x(), want.x(), 1e-9) << threshold << " " << reverse << " " << k;
          EXPECT_NEAR(got.y(), want.y(), 1e-9) << threshold << " " << reverse << " " << k;
          EXPECT_NEAR(AngleDiff(got.yaw(), want.yaw()), 0.0, 1e-9) << threshold << " " << reverse << " " << k;
        }
      }
    }
    EXPECT_GT(conflicts, 40) << max_dist;  // the poses do test both verdicts
    EXPECT_LT(conflicts, 360) << max_dist;
  }
}

TEST(Emcl2Test, ExpansionResetFiresOnlyWhenTheScanDisagrees) {
  const auto grid = MakeRoomGrid();
  SimOptions o;
  const Pose2 truth(2.5, 1.5, 0.0);
  const LaserScan scan = SimulateScan(*grid, truth, o, 7);
  Emcl2Config c;
  auto good = Emcl2::Create(grid, c, 1);
  ASSERT_TRUE(good.ok()) << good.status().ToString();
  (*good)->SetPose(truth, Eigen::Vector3d(0.02 * 0.02, 0.02 * 0.02, 0.01 * 0.01).asDiagonal());
  const FilterUpdate ok = (*good)->Update(Pose2(), scan);
  EXPECT_TRUE(ok.updated);
  EXPECT_FALSE(ok.reset);
  EXPECT_GE(ok.emcl_alpha, 0.9);
  auto bad = Emcl2::Create(grid, c, 1);
  ASSERT_TRUE(bad.ok());
  (*bad)->SetPose(Pose2(3.0, 1.5, 0.0), Eigen::Vector3d(0.02 * 0.02, 0.02 * 0.02, 0.01 * 0.01).asDiagonal());
  const FilterUpdate wrong = (*bad)->Update(Pose2(), scan);
  EXPECT_TRUE(wrong.reset);
  EXPECT_LT(wrong.emcl_alpha, c.alpha_threshold);
  // The likelihood-mode statistic (emcl v1) is the mean beam likelihood.
  c.alpha_mode = "likelihood";
  c.alpha_threshold = 0.3;
  auto lik = Emcl2::Create(grid, c, 1);
  ASSERT_TRUE(lik.ok());
  (*lik)->SetPose(truth, Eigen::Matrix3d::Zero());
  const FilterUpdate l = (*lik)->Update(Pose2(), scan);
  EXPECT_GT(l.emcl_alpha, 0.5);
  EXPECT_LE(l.emcl_alpha, 1.0);
  EXPECT_FALSE(l.reset);
}

TEST(Emcl2Test, ConfigValidationNamesTheField) {
  Emcl2Config c;
  c.extraction_rate = 0.0;
  const auto r = Emcl2::Create(MakeRoomGrid(), c, 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("emcl2.extraction_rate"), std::string::npos) << r.status().message();
  c = Emcl2Config{};
  EXPECT_FALSE(Emcl2::Create(nullptr, c, 1).ok());
}

}  // namespace
}  // namespace locstudio
