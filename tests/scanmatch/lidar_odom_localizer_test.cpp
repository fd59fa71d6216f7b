#include "engine/pipeline/lidar_odom_localizer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/config_io.h"
#include "engine/pipeline/runner.h"
#include "tests/scanmatch/odometry_scenes.h"

namespace locstudio {
namespace {

TEST(LidarOdomEntryTest, IsNamedAndNeedsNoMap) {
  const LocalizerEntry e = LidarOdomEntry();
  EXPECT_EQ(e.name, "lidar_odom");
  EXPECT_FALSE(e.needs_map);
  auto factory = e.make_factory();
  auto params = factory->Parameters();
  ASSERT_EQ(params.size(), 1u);
  EXPECT_EQ(params[0].section(), "lidar_odom");
  EXPECT_NE(params[0].Find("submap.scans"), nullptr);
  auto loc = factory->Create(nullptr, 1);
  ASSERT_TRUE(loc.ok()) << loc.status().ToString();
  EXPECT_EQ((*loc)->Name(), "lidar_odom");
}

TEST(LidarOdomEntryTest, InvalidParametersAreAnErrorFromCreate) {
  auto factory = LidarOdomEntry().make_factory();
  auto params = factory->Parameters();
  ASSERT_TRUE(ApplyOverride("lidar_odom.match.max_distance=0.05", params).ok());
  auto loc = factory->Create(nullptr, 1);
  ASSERT_FALSE(loc.ok());
  EXPECT_NE(loc.status().message().find("lidar_odom.match.max_distance"), std::string::npos) << loc.status().message();
}

TEST(LidarOdomLocalizerTest, RunnerReplaysALogWithOdometryAndFillsTheDiagnostics) {
  const testing::OdometryScene scene = testing::OfficeScene();
  testing::OdometryNoise noise;
  noise.scale_sigma = 0.05;
  noise.yaw_sigma_rad = 0.005;
  const SensorLog log = testing::SceneLog(scene, noise, 21);
  LidarOdomLocalizer loc{LidarOdomPipelineConfig{}};
  auto run = RunLocalizer(log, loc, InitialPose::At(scene.path.front()));
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->trajectory.size(), scene.path.size());
  ASSERT_EQ(run->diagnostics.size(), scene.path.size());
  EXPECT_FALSE(run->diagnostics[0].updated);  // the first scan only starts the submap
  for (std::size_t i = 1; i < run->diagnostics.size(); ++i) {
    const StepDiagnostics& d = run->diagnostics[i];
    ASSERT_TRUE(d.updated) << i;
    EXPECT_TRUE(std::isfinite(d.scan_match_score)) << i;
    EXPECT_TRUE(std::isfinite(d.rank_ratio)) << i;
    EXPECT_TRUE(std::isfinite(d.update_time_ms)) << i;
    EXPECT_FALSE(d.degenerate) << i;
    EXPECT_LT(d.spread_m, 0.05) << i;
  }
  const Pose2 end = run->trajectory.poses().back().pose.ToPose2();
  EXPECT_LT((end.translation() - scene.path.back().translation()).norm(), 0.01 * scene.PathLength());
  EXPECT_GT(run->timings.updates, 0u);
  EXPECT_GT(run->timings.update_median_ms, 0.0);
}

TEST(LidarOdomLocalizerTest, OdometrySourceNoneAndGlobalStartWork) {
  const testing::OdometryScene scene = testing::RoomScene();
  const SensorLog log = testing::SceneLog(scene, testing::OdometryNoise{}, 22);
  LidarOdomPipelineConfig config;
  config.odometry = OdometrySource::kNone;
  LidarOdomLocalizer loc(config);
  // A global start puts the map frame at the first scan's pose.
  auto run = RunLocalizer(log, loc, InitialPose::Global());
  ASSERT_TRUE(run.ok());
  const Pose2 rel_truth = scene.path.front().Inverse() * scene.path.back();
  const Pose2 est = run->trajectory.poses().back().pose.ToPose2();
  EXPECT_LT((est.translation() - rel_truth.translation()).norm(), 0.1);
  // Scans of another laser are ignored.
  config.laser = "rear";
  LidarOdomLocalizer rear(config);
  auto none = RunLocalizer(log, rear, InitialPose::At(scene.path.front()));
  ASSERT_TRUE(none.ok());
  for (const StepDiagnostics& d : none->diagnostics) EXPECT_FALSE(d.updated);
}

}  // namespace
}  // namespace locstudio
