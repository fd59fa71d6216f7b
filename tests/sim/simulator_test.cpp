#include "engine/sim/simulator.h"

#include <gtest/gtest.h>

#include "engine/sim/scenario.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

Scenario Preset(const std::string& name, double duration_s) {
  auto sc = LoadScenarioFile((sim_testing::PresetDir(name) / "scenario.yaml").string());
  EXPECT_TRUE(sc.ok()) << sc.status().ToString();
  if (!sc.ok()) return {};
  sc->settings.duration_s = duration_s;
  return *sc;
}

TEST(SimulatorTest, SameSeedGivesTheSameLogBitForBit) {
  const Scenario sc = Preset("dynamic-corridor", 15.0);
  auto a = Simulate(sc);
  auto b = Simulate(sc);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().ToString();
  sim_testing::ExpectSameLog(a->log, b->log);
  ASSERT_EQ(a->people.size(), b->people.size());
  for (std::size_t i = 0; i < a->people.size(); ++i) EXPECT_EQ(a->people[i].positions, b->people[i].positions);

  Scenario other = sc;
  other.settings.seed += 1;
  other.camera.enabled = false;  // the camera's seed dependence is in camera_sim_test.cpp
  auto c = Simulate(other);
  ASSERT_TRUE(c.ok());
  const auto sa = a->log.All<LaserScan>(), sc_ = c->log.All<LaserScan>();
  ASSERT_EQ(sa.size(), sc_.size());
  EXPECT_NE(sa[10]->ranges_m, sc_[10]->ranges_m);
  EXPECT_NE(a->log.All<Odometry>().back()->T_odom_base.x(), c->log.All<Odometry>().back()->T_odom_base.x());
  // Ground truth does not depend on the seed.
  EXPECT_TRUE(sim_testing::SamePose3(a->log.All<GroundTruthPose>().back()->T_world_base,
                                     c->log.All<GroundTruthPose>().back()->T_world_base));
}

TEST(SimulatorTest, AddingPeopleLeavesTheOtherComponentsNoiseUnchanged) {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.settings.duration_s = 5.0;
  sc.waypoints = {{1, 1, 0, 0}, {8, 1, 0, 0}, {8, 4, 0, 0}};
  sc.lidar.range_sigma_m = 0.02;
  sc.lidar.dropout_probability = 0.05;
  sc.lidar.beams = 360;
  sc.lidar.fov_rad = 2 * M_PI;
  auto base = Simulate(sc);
  ASSERT_TRUE(base.ok()) << base.status().ToString();

  Scenario crowded = sc;
  PeopleGroup g;
  g.count = 5;
  g.spawn_min = {3, 2};
  g.spawn_max = {7, 5};
  g.has_spawn_box = true;
  crowded.people.push_back(g);
  auto more = Simulate(crowded);
  ASSERT_TRUE(more.ok()) << more.status().ToString();

  const auto odom_a = base->log.All<Odometry>(), odom_b = more->log.All<Odometry>();
  ASSERT_EQ(odom_a.size(), odom_b.size());
  for (std::size_t i = 0; i < odom_a.size(); ++i)
    ASSERT_TRUE(sim_testing::SamePose2(odom_a[i]->T_odom_base, odom_b[i]->T_odom_base));
  const auto imu_a = base->log.All<Imu>(), imu_b = more->log.All<Imu>();
  for (std::size_t i = 0; i < imu_a.size(); ++i) ASSERT_EQ(imu_a[i]->accel_mps2, imu_b[i]->accel_mps2);
  // LiDAR: every beam whose ray does not pass through a person reads exactly
  // the same noisy value; the beams that do pass through one mostly differ.
  const auto scans_a = base->log.All<LaserScan>(), scans_b = more->log.All<LaserScan>();
  const auto truth = more->log.All<GroundTruthPose>();
  std::size_t clear = 0, through = 0, through_differ = 0;
  for (std::size_t s = 0; s < scans_a.size(); ++s) {
    const double t = StampToSeconds(scans_a[s]->stamp);
    const Pose2 laser = truth[s * 10]->T_world_base.ToPose2() * scans_a[s]->T_base_laser;
    ASSERT_EQ(truth[s * 10]->stamp, scans_a[s]->stamp);
    for (std::size_t i = 0; i < scans_a[s]->ranges_m.size(); ++i) {
      const double a = laser.yaw() + static_cast<double>(scans_a[s]->AngleOf(i));
      const Eigen::Vector2d u(std::cos(a), std::sin(a));
      bool hits = false;
      for (const auto& person : more->people) {
        const Eigen::Vector2d w = person.PositionAt(t) - laser.translation();
        hits = hits || (w.norm() < person.radius_m + 1e-6) ||
               (u.dot(w) > 0 && std::abs(u.x() * w.y() - u.y() * w.x()) < person.radius_m + 1e-6);
      }
      const bool equal = scans_a[s]->ranges_m[i] == scans_b[s]->ranges_m[i];
      if (!hits) {
        ASSERT_TRUE(equal) << "scan " << s << " beam " << i;
        ++clear;
      } else {
        ++through;
        through_differ += !equal;
      }
    }
  }
  EXPECT_GT(through, 500u);
  EXPECT_GT(through_differ, through / 2);
  EXPECT_GT(clear, through);
  // And adding people at the end does not move the first ones.
  Scenario two_groups = crowded;
  two_groups.people.push_back(g);
  auto most = Simulate(two_groups);
  ASSERT_TRUE(most.ok());
  for (std::size_t p = 0; p < 5; ++p) EXPECT_EQ(most->people[p].positions, more->people[p].positions);
}

TEST(SimulatorTest, LogHoldsEveryStreamInOrderWithParamsAndExtrinsics) {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.settings.name = "room";
  sc.settings.duration_s = 3.0;
  sc.lidar.rate_hz = 10;
  sc.odometry.rate_hz = 50;
  sc.imu.rate_hz = 200;
  sc.settings.ground_truth_rate_hz = 100;
  sc.lidar.x_m = 0.25;
  auto r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const SensorLog& log = r->log;
  EXPECT_EQ(log.Count(SensorKind::kLaserScan), 31u);
  EXPECT_EQ(log.Count(SensorKind::kOdometry), 151u);
  EXPECT_EQ(log.Count(SensorKind::kImu), 601u);
  EXPECT_EQ(log.Count(SensorKind::kGroundTruth), 301u);
  for (std::size_t i = 1; i < log.size(); ++i) {
    const Timestamp a = StampOf(log[i - 1]), b = StampOf(log[i]);
    ASSERT_LE(a, b);
    if (a == b) {
      ASSERT_LT(log[i - 1].index(), log[i].index()) << "ties: laser, odometry, imu, ground truth";
    }
  }
  EXPECT_EQ(log.name, "room");
  EXPECT_EQ(log.params.at("sim.lidar.x"), "0.25");
  EXPECT_EQ(log.params.at("sim.odometry.alpha1"), "0.002");
  EXPECT_EQ(log.params.at("sim.people"), "0");
  ASSERT_EQ(log.extrinsics.size(), 2u);
  EXPECT_EQ(log.extrinsics[0].sensor, "laser");
  EXPECT_EQ(log.extrinsics[0].T_base_sensor.translation().x(), 0.25);
  EXPECT_EQ(log.All<LaserScan>().front()->T_base_laser.x(), 0.25);
  // The world grid: walls occupied, inside free, outside unknown.
  const OccupancyGrid& g = r->world_grid;
  EXPECT_EQ(g.At(g.WorldToCell({5.0, 0.0})->x(), g.WorldToCell({5.0, 0.0})->y()), OccupancyGrid::kOccupied);
  EXPECT_EQ(g.At(g.WorldToCell({5.0, 3.0})->x(), g.WorldToCell({5.0, 3.0})->y()), OccupancyGrid::kFree);
  EXPECT_EQ(g.At(g.WorldToCell({5.0, -0.5})->x(), g.WorldToCell({5.0, -0.5})->y()), OccupancyGrid::kUnknown);
  EXPECT_NEAR(g.CellCenter(g.WorldToCell({5.0, 0.0})->x(), g.WorldToCell({5.0, 0.0})->y()).y(), 0.0, 1e-9);
  EXPECT_EQ(r->walls.size(), 4u);
  EXPECT_EQ(r->walls[0].appearance, "textured");
}

TEST(SimulatorTest, GridWorldNeedsTheCallersMapAndCancelStops) {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.walls.clear();
  sc.world.map = "somewhere/map.yaml";
  auto r = Simulate(sc);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("somewhere/map.yaml"), std::string::npos);
  OccupancyGrid grid(100, 60, 0.1, Pose2(0, 0, 0), OccupancyGrid::kFree);
  for (int ix = 0; ix < 100; ++ix) grid.Set(ix, 0, OccupancyGrid::kOccupied);
  auto ok = Simulate(sc, &grid);
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_TRUE(ok->world_grid == grid);
  EXPECT_TRUE(ok->walls.empty());
  CancelToken cancel;
  cancel.Cancel();
  EXPECT_EQ(Simulate(sc, &grid, {}, &cancel).status().code(), StatusCode::kCancelled);
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

TEST(SimulatorTest, APathThroughAWallIsRefusedNamingTheWaypointAndTheWall) {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.camera.enabled = false;
  sc.waypoints = {{1.0, 1.0, 0.0, 0.0}, {8.0, 1.0, 0.0, 0.0}, {14.0, 1.0, 0.0, 0.0}};
  const auto r = Simulate(sc, nullptr, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("robot.waypoints[2] (14, 1)"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("the wall (10, 0)-(10, 6) at (10, 1)"), std::string::npos)
      << r.status().message();
  sc.waypoints.pop_back();
  EXPECT_TRUE(Simulate(sc, nullptr, {}).ok());
}

TEST(SimulatorTest, TheSizeGuardsApplyToTheScenarioAsOverriddenNotAsRead) {
  // An hour with the default camera is too much data; the reader must not
  // refuse it, since an override may turn the camera off.
  const std::string text =
      "scenario: {duration: 3600}\nworld:\n  walls:\n    - {points: [[0, 0], [10, 0], [10, 6], [0, 6], [0, 0]]}\n"
      "robot:\n  waypoints: [[1, 1], [8, 1]]\ncamera: {enabled: true}\n";
  auto sc = ParseScenarioYaml(text, "hour.yaml");
  ASSERT_TRUE(sc.ok()) << sc.status().ToString();
  EXPECT_NE(sc->Validate().message().find("12 GB"), std::string::npos) << sc->Validate().message();
  sc->camera.enabled = false;
  EXPECT_TRUE(sc->Validate().ok()) << sc->Validate().message();
}

}  // namespace
}  // namespace locstudio
