#include "engine/scanmatch/lidar_odometry.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "tests/scanmatch/odometry_scenes.h"

namespace locstudio {
namespace {

using testing::OdometryNoise;
using testing::OdometryScene;

double PositionError(const ScanMatchResult& r, const Pose2& truth) {
  return (r.T_map_base.translation() - truth.translation()).norm();
}

OdometryNoise TypicalWheelNoise() {
  OdometryNoise n;
  n.scale_sigma = 0.05;
  n.lateral_sigma_m = 0.005;
  n.yaw_sigma_rad = 0.005;
  return n;
}

TEST(LidarOdometryTest, FirstScanIsInsertedAtTheStartPose) {
  const OdometryScene scene = testing::OfficeScene();
  LidarOdometry lo(LidarOdometryConfig{});
  const Pose2 start(3.0, 2.0, 0.3);
  lo.Reset(start);
  EXPECT_EQ(lo.matching_submap(), nullptr);
  const ScanMatchResult r = lo.AddScan(testing::SimulateScan(scene.world, start, scene.sim, nullptr), std::nullopt);
  EXPECT_FALSE(r.matched);
  EXPECT_TRUE(r.inserted);
  EXPECT_EQ(r.T_map_base.x(), start.x());
  EXPECT_EQ(r.T_map_base.yaw(), start.yaw());
  EXPECT_EQ(lo.scans_inserted(), 1u);
  ASSERT_NE(lo.matching_submap(), nullptr);
  // Reset forgets the submaps.
  lo.Reset(Pose2());
  EXPECT_EQ(lo.matching_submap(), nullptr);
  EXPECT_EQ(lo.pose().x(), 0.0);
}

TEST(LidarOdometryTest, KeptSubmapsAreHandedOverWithTheirOriginsWhenDropped) {
  const OdometryScene scene = testing::OfficeScene();
  LidarOdometryConfig config;
  config.submap.scans = 5;
  config.submap.motion_min_distance_m = 0.0;  // every scan is inserted
  config.submap.motion_min_angle_rad = 0.0;
  LidarOdometry lo(config);
  lo.KeepFinishedSubmaps(true);
  lo.Reset(scene.path.front());
  std::vector<Pose2> inserted;
  std::vector<FinishedSubmap> finished;
  for (std::size_t k = 0; k < 22; ++k) {
    const ScanMatchResult r =
        lo.AddScan(testing::SimulateScan(scene.world, scene.path[k], scene.sim, nullptr), std::nullopt);
    ASSERT_TRUE(r.inserted);
    inserted.push_back(r.T_map_base);
    const auto active = lo.active_submaps();
    ASSERT_FALSE(active.empty());
    EXPECT_EQ(lo.matching_submap_id(), active.front().first);
    for (FinishedSubmap& f : lo.TakeFinishedSubmaps()) finished.push_back(std::move(f));
  }
  // Submap n (1-based) starts at scan 5 (n - 1) and is dropped, holding 10
  // scans, when submap n + 2 starts: after 22 scans submaps 1, 2 and 3 are
  // finished, 4 and 5 active.
  ASSERT_EQ(finished.size(), 3u);
  for (std::size_t i = 0; i < finished.size(); ++i) {
    EXPECT_EQ(finished[i].id, i + 1);
    EXPECT_EQ(finished[i].origin.x(), inserted[5 * i].x());
    EXPECT_EQ(finished[i].origin.yaw(), inserted[5 * i].yaw());
    EXPECT_EQ(finished[i].scans, 10);
    EXPECT_GT(finished[i].grid.width(), 0);
  }
  // Flushing hands over the active ones too; without keeping, nothing is kept.
  EXPECT_EQ(lo.TakeFinishedSubmaps(/*flush=*/true).size(), 2u);
  LidarOdometry plain(config);
  plain.Reset(scene.path.front());
  for (std::size_t k = 0; k < 22; ++k) {
    plain.AddScan(testing::SimulateScan(scene.world, scene.path[k], scene.sim, nullptr), std::nullopt);
  }
  EXPECT_TRUE(plain.TakeFinishedSubmaps().empty());
}

TEST(LidarOdometryTest, DriftStaysBelowOnePercentWithNoisyOdometry) {
  const OdometryScene scene = testing::OfficeScene();
  const SensorLog log = testing::SceneLog(scene, TypicalWheelNoise(), 11);
  const auto results = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
  ASSERT_EQ(results.size(), scene.path.size());
  const double length = scene.PathLength();
  ASSERT_GT(length, 40.0);
  const double final_error = PositionError(results.back(), scene.path.back());
  EXPECT_LT(final_error, 0.01 * length) << "final error " << final_error << " m over " << length << " m";
  EXPECT_LT(std::abs(AngleDiff(results.back().T_map_base.yaw(), scene.path.back().yaw())), 0.01);
  double max_error = 0.0;
  for (std::size_t i = 0; i < results.size(); ++i)
    max_error = std::max(max_error, PositionError(results[i], scene.path[i]));
  EXPECT_LT(max_error, 0.01 * length);
  // The wheel odometry alone is far worse (so the test can fail).
  Pose2 odom_end;
  for (const SensorEvent& e : log) {
    if (const auto* o = std::get_if<Odometry>(&e)) odom_end = o->T_odom_base;
  }
  EXPECT_GT((odom_end.translation() - scene.path.back().translation()).norm(), 5.0 * final_error);
}

TEST(LidarOdometryTest, DriftStaysBelowOnePercentWithoutOdometry) {
  const OdometryScene scene = testing::OfficeScene();
  const SensorLog log = testing::SceneLog(scene, OdometryNoise{}, 12);
  const auto results = testing::RunOdometry(scene, log, LidarOdometryConfig{}, false);
  const double length = scene.PathLength();
  const double final_error = PositionError(results.back(), scene.path.back());
  EXPECT_LT(final_error, 0.01 * length) << "final error " << final_error << " m over " << length << " m";
}

TEST(LidarOdometryTest, ScoreCovarianceAndDiagnosticsAreSaneInAStructuredWorld) {
  const OdometryScene scene = testing::OfficeScene();
  const SensorLog log = testing::SceneLog(scene, TypicalWheelNoise(), 13);
  const auto results = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
  std::size_t matched = 0, degenerate = 0, inserted = 0;
  std::vector<double> scores;
  for (const ScanMatchResult& r : results) {
    inserted += r.inserted ? 1 : 0;
    if (!r.matched) continue;
    ++matched;
    degenerate += r.degenerate ? 1 : 0;
    scores.push_back(r.score);
    EXPECT_GE(r.score, 0.0);
    EXPECT_LE(r.score, 1.0);
    EXPECT_GT(r.iterations, 0);
    EXPECT_GT(r.rank_ratio, 0.05);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(r.covariance);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);                          // positive definite
    EXPECT_LT((r.covariance.topLeftCorner<2, 2>().trace()), 0.05 * 0.05);  // position sigma < 5 cm
    EXPECT_TRUE((r.covariance - r.covariance.transpose()).isZero(1e-15));
  }
  EXPECT_EQ(matched, results.size() - 1);  // all but the first
  EXPECT_EQ(degenerate, 0u);
  std::nth_element(scores.begin(), scores.begin() + static_cast<std::ptrdiff_t>(scores.size() / 2), scores.end());
  EXPECT_GT(scores[scores.size() / 2], 0.5);
  // Motion filter: 0.15 m steps and 0.1 rad turns insert most scans, not all.
  EXPECT_GT(inserted, results.size() / 3);
  EXPECT_LT(inserted, results.size());
}

TEST(LidarOdometryTest, SameInputGivesTheSamePosesBitForBit) {
  const OdometryScene scene = testing::OfficeScene();
  const SensorLog log = testing::SceneLog(scene, TypicalWheelNoise(), 14);
  const auto a = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
  const auto b = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double va[4] = {a[i].T_map_base.x(), a[i].T_map_base.y(), a[i].T_map_base.yaw(), a[i].score};
    const double vb[4] = {b[i].T_map_base.x(), b[i].T_map_base.y(), b[i].T_map_base.yaw(), b[i].score};
    ASSERT_EQ(std::memcmp(va, vb, sizeof va), 0) << i;
    ASSERT_EQ(std::memcmp(a[i].covariance.data(), b[i].covariance.data(), 9 * sizeof(double)), 0) << i;
  }
}

TEST(LidarOdometryTest, CorridorLeavesTheAlongAxisToOdometryAndIsFlaggedDegenerate) {
  const OdometryScene scene = testing::CorridorScene();
  OdometryNoise noise;
  noise.scale_bias = 0.04;  // the wheels over-report 4 % of the travel
  noise.lateral_sigma_m = 0.005;
  noise.yaw_sigma_rad = 0.003;
  const SensorLog log = testing::SceneLog(scene, noise, 15);
  const auto results = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
  std::size_t matched = 0, degenerate = 0;
  double max_cross = 0.0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ScanMatchResult& r = results[i];
    // Point spread: along-corridor variance ~6 m^2 (10 m range), across 1 m^2.
    EXPECT_LT(r.rank_ratio, 0.2) << i;
    max_cross = std::max(max_cross, std::abs(r.T_map_base.y() - scene.path[i].y()));
    if (!r.matched) continue;
    ++matched;
    degenerate += r.degenerate ? 1 : 0;
    EXPECT_LT(r.hessian_ratio, 0.01) << i;
  }
  const auto along = [&](std::size_t i) { return results[i].T_map_base.x() - scene.path[i].x(); };
  const std::size_t n = results.size();
  EXPECT_GT(along(n - 1), 0.4);                 // ~4 % of 20 m, following the odometry
  EXPECT_GT(along(n - 1), 2.0 * along(n / 4));  // and growing
  EXPECT_LT(max_cross, 0.05);                   // the walls pin the cross axis
  EXPECT_LT(std::abs(AngleDiff(results.back().T_map_base.yaw(), scene.path.back().yaw())), 0.01);
  EXPECT_GE(static_cast<double>(degenerate), 0.9 * static_cast<double>(matched)) << degenerate << " / " << matched;
  // Its covariance says so: far larger along the corridor than across.
  const Eigen::Matrix3d& c = results.back().covariance;
  EXPECT_GT(c(0, 0), 20.0 * c(1, 1));
}

TEST(LidarOdometryTest, RoomIsNotFlaggedDegenerate) {
  const OdometryScene scene = testing::RoomScene();
  const SensorLog log = testing::SceneLog(scene, TypicalWheelNoise(), 16);
  const auto results = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
  std::size_t matched = 0, degenerate = 0;
  for (const ScanMatchResult& r : results) {
    EXPECT_GT(r.rank_ratio, 0.5);  // vs < 0.2 in the corridor
    if (!r.matched) continue;
    ++matched;
    degenerate += r.degenerate ? 1 : 0;
    EXPECT_GT(r.hessian_ratio, 0.3);  // vs < 0.01 in the corridor
  }
  EXPECT_GT(matched, 100u);
  EXPECT_EQ(degenerate, 0u);
  EXPECT_LT(PositionError(results.back(), scene.path.back()), 0.05);
}

TEST(LidarOdometryConfigTest, ValidateNamesTheField) {
  LidarOdometryConfig c;
  EXPECT_TRUE(ValidateConfig(c, "lidar_odom").ok());
  c.match.max_distance_m = 0.05;
  const Status s = ValidateConfig(c, "lidar_odom");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("lidar_odom.match.max_distance"), std::string::npos) << s.message();
  LidarOdometryConfig r;
  r.submap.scans = 0;
  const Status range = ValidateConfig(r, "lidar_odom");
  ASSERT_FALSE(range.ok());
  EXPECT_NE(range.message().find("lidar_odom.submap.scans"), std::string::npos) << range.message();
}

}  // namespace
}  // namespace locstudio
