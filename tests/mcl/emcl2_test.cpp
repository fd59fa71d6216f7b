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
  EXPECT_FLOAT_EQ(model.Value(4.05, 1.0), 1.0f);                   // inside the wall from the bottom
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

struct WalkCase {
  double max_dist;
  bool laser_at_base;  // else the synthetic world's mount, 0.2 m ahead of the base
  int scan_increment;
};

TEST(Emcl2ScanModelTest, SkippingRayWalkAgreesWithTheCellByCellWalk) {
  // WallConflict skips samples that cannot change a beam's verdict and
  // walks few beams of a pose that does not conflict; on poses around the
  // truth (right, near, through walls and off the map) it must give the
  // verdict and the sensor reset of the plain walk (WallConflictReference)
  // every time.
  const auto grid = MakeRoomGrid();
  const Pose2 truth(2.5, 1.5, 0.3);
  for (const WalkCase wc : {WalkCase{0.2, true, 1}, WalkCase{0.5, true, 1}, WalkCase{0.2, false, 3}}) {
    SCOPED_TRACE(::testing::Message() << wc.max_dist << " " << wc.laser_at_base << " " << wc.scan_increment);
    SimOptions o;
    if (wc.laser_at_base) o.T_base_laser = Pose2();
    ASSERT_NE(SimOptions().T_base_laser.translation().norm(), 0.0);  // the mount case is one
    const LaserScan scan = SimulateScan(*grid, truth, o, 3);
    Emcl2ScanModel model(*grid, wc.max_dist);
    ASSERT_GT(model.SetScan(scan, 0, 0, wc.scan_increment), 200u / static_cast<unsigned>(wc.scan_increment));
    Rng rng(11);
    int conflicts = 0;
    for (int k = 0; k < 400; ++k) {
      const double spread = k < 150 ? 0.03 : (k < 300 ? 0.1 : 1.0);
      Pose2 p(truth.x() + rng.Gaussian(0, spread), truth.y() + rng.Gaussian(0, spread),
              truth.yaw() + rng.Gaussian(0, 0.3 * spread));
      Pose2 unmoved = p;
      const bool expected = model.WallConflictReference(&unmoved, 0.1, false, false);
      EXPECT_EQ(unmoved.x(), p.x());  // no sensor reset asked for
      Pose2 q = p;
      EXPECT_EQ(model.WallConflict(&q, 0.1, false, false), expected) << p.x() << " " << p.y();
      conflicts += expected ? 1 : 0;
      // The sensor reset picks the same run (the first to span the
      // threshold, in either walking order) and moves the pose the same way;
      // also for a run of a single beam and for one wider than most runs.
      for (const double threshold : {0.0, 0.1, 0.3}) {
        for (const bool reverse : {false, true}) {
          Pose2 want = p, got = p;
          const bool w = model.WallConflictReference(&want, threshold, true, reverse);
          ASSERT_EQ(model.WallConflict(&got, threshold, true, reverse), w) << threshold << " " << reverse << " " << k;
          EXPECT_NEAR(got.x(), want.x(), 1e-9) << threshold << " " << reverse << " " << k;
          EXPECT_NEAR(got.y(), want.y(), 1e-9) << threshold << " " << reverse << " " << k;
          EXPECT_NEAR(AngleDiff(got.yaw(), want.yaw()), 0.0, 1e-9) << threshold << " " << reverse << " " << k;
        }
      }
    }
    EXPECT_GT(conflicts, 40);  // the poses do test both verdicts
    EXPECT_LT(conflicts, 360);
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
  c.alpha_mode = Emcl2AlphaMode::kLikelihood;
  c.alpha_threshold = 0.3;
  auto lik = Emcl2::Create(grid, c, 1);
  ASSERT_TRUE(lik.ok());
  (*lik)->SetPose(truth, Eigen::Matrix3d::Zero());
  const FilterUpdate l = (*lik)->Update(Pose2(), scan);
  EXPECT_GT(l.emcl_alpha, 0.5);
  EXPECT_LE(l.emcl_alpha, 1.0);
  EXPECT_FALSE(l.reset);
}

TEST(Emcl2Test, ExpansionResetMovesEachParticleWithinTheRadiiAndWidensTheCloud) {
  // A 20 m x 20 m open map with one wall far away, and a scan whose 181
  // readings all end 1 m out, in the open: every particle's likelihood is
  // 0, so alpha (likelihood mode: emcl's mean beam likelihood) is 0 and the
  // expansion reset fires; the weights vanish again after it, so the update
  // does not resample and leaves the reset's particles, one for one, in
  // their order. No motion: the motion update adds no noise.
  auto grid = std::make_shared<OccupancyGrid>(400, 400, 0.05, Pose2(-10.0, -10.0, 0.0), OccupancyGrid::kFree);
  for (int ix = 0; ix < grid->width(); ++ix) grid->Set(ix, grid->height() - 1, OccupancyGrid::kOccupied);
  LaserScan scan;
  scan.angle_min_rad = static_cast<float>(-M_PI / 2);
  scan.angle_increment_rad = static_cast<float>(M_PI / 180);
  scan.range_max_m = 10.0f;
  scan.ranges_m.assign(181, 1.0f);
  Emcl2Config c;
  c.alpha_mode = Emcl2AlphaMode::kLikelihood;
  c.expansion_radius_position = 0.3;
  c.expansion_radius_orientation = 0.2;
  auto filter = Emcl2::Create(grid, c, 4);
  ASSERT_TRUE(filter.ok()) << filter.status().ToString();
  Emcl2& f = **filter;
  f.SetPose(Pose2(1.0, -2.0, 0.3), Eigen::Vector3d(0.02 * 0.02, 0.02 * 0.02, 0.01 * 0.01).asDiagonal());
  const std::vector<PoseSample> before = f.particles();
  const PoseStatistics spread_before = f.estimate();
  const FilterUpdate r = f.Update(Pose2(), scan);
  ASSERT_TRUE(r.updated);
  EXPECT_EQ(r.beams, 181);
  EXPECT_EQ(r.emcl_alpha, 0.0);
  EXPECT_TRUE(r.reset);
  ASSERT_FALSE(r.resampled);
  const std::vector<PoseSample>& after = f.particles();
  ASSERT_EQ(after.size(), before.size());
  // Each particle moves by a uniform length in [-r, r] in a uniform
  // direction and turns by a uniform angle in [-r_theta, r_theta]
  // (emcl2's expansionReset): never beyond the radii, |length| and |turn|
  // average half of them, and the weights are uniform again.
  double sum_d = 0.0, max_d = 0.0, sum_yaw = 0.0, max_yaw = 0.0;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const double d = (after[i].pose.translation() - before[i].pose.translation()).norm();
    const double dyaw = std::abs(AngleDiff(after[i].pose.yaw(), before[i].pose.yaw()));
    ASSERT_LE(d, c.expansion_radius_position + 1e-12) << i;
    ASSERT_LE(dyaw, c.expansion_radius_orientation + 1e-12) << i;
    EXPECT_DOUBLE_EQ(after[i].weight, 1.0 / static_cast<double>(after.size())) << i;
    sum_d += d;
    sum_yaw += dyaw;
    max_d = std::max(max_d, d);
    max_yaw = std::max(max_yaw, dyaw);
  }
  const auto n = static_cast<double>(after.size());
  EXPECT_NEAR(sum_d / n, 0.5 * c.expansion_radius_position, 0.05 * c.expansion_radius_position);
  EXPECT_NEAR(sum_yaw / n, 0.5 * c.expansion_radius_orientation, 0.05 * c.expansion_radius_orientation);
  EXPECT_GT(max_d, 0.95 * c.expansion_radius_position);
  EXPECT_GT(max_yaw, 0.95 * c.expansion_radius_orientation);
  // The cloud widens: the position spread from 2 cm to about r / sqrt(6)
  // (0.12 m), the heading spread from 0.01 rad to about r_theta / sqrt(3)
  // (0.12 rad).
  EXPECT_LT(spread_before.spread_m, 0.03);
  EXPECT_LT(spread_before.spread_rad, 0.015);
  EXPECT_NEAR(f.estimate().spread_m, 0.3 / std::sqrt(6.0), 0.015);
  EXPECT_NEAR(f.estimate().spread_rad, 0.2 / std::sqrt(3.0), 0.015);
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
