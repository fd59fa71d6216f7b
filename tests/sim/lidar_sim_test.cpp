#include "engine/sim/lidar_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance from p along angle a to the inside of the box [0, w] x [0, h].
double InsideBox(const Eigen::Vector2d& p, double a, double w, double h) {
  const double c = std::cos(a), s = std::sin(a);
  const double tx = c > 0 ? (w - p.x()) / c : c < 0 ? -p.x() / c : kInf;
  const double ty = s > 0 ? (h - p.y()) / s : s < 0 ? -p.y() / s : kInf;
  return std::min(tx, ty);
}

// Slab test against the box [lo, hi] seen from outside; kInf when missed.
double OutsideBox(const Eigen::Vector2d& p, double a, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double d[2] = {std::cos(a), std::sin(a)};
  double t_in = 0.0, t_out = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p[k] < lo[k] || p[k] > hi[k]) return kInf;
      continue;
    }
    double t0 = (lo[k] - p[k]) / d[k], t1 = (hi[k] - p[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return t_in <= t_out ? t_in : kInf;
}

struct Room {
  World world;
  Eigen::Vector2d pillar_lo{6.0, 3.5}, pillar_hi{7.0, 4.5};
};

Room MakeRoom() {
  Room room;
  std::vector<WallSegment> walls = {
      {{0, 0}, {10, 0}, ""}, {{10, 0}, {10, 6}, ""}, {{10, 6}, {0, 6}, ""}, {{0, 6}, {0, 0}, ""}};
  const auto& lo = room.pillar_lo;
  const auto& hi = room.pillar_hi;
  walls.push_back({lo, {hi.x(), lo.y()}, "", WallChange::kNone});
  walls.push_back({{hi.x(), lo.y()}, hi, "", WallChange::kNone});
  walls.push_back({hi, {lo.x(), hi.y()}, "", WallChange::kNone});
  walls.push_back({{lo.x(), hi.y()}, lo, "", WallChange::kNone});
  room.world = World::FromWalls(walls, {}, "textured", 0.05, 0.5, {{1.0, 1.0}}).value();
  return room;
}

TEST(LidarSimTest, RangesMatchAnalyticRaySegmentDistances) {
  const Room room = MakeRoom();
  LidarSettings ls;
  ls.beams = 720;
  ls.fov_rad = 2 * M_PI;
  ls.range_sigma_m = 0.0;
  ls.x_m = 0.2;
  ls.y_m = 0.1;
  ls.yaw_rad = 0.3;
  LidarSim lidar(ls, 1);
  const Pose2 T_world_base(3.0, 2.0, 0.7);
  const LaserScan scan = lidar.Scan(123, T_world_base, room.world, {});
  ASSERT_EQ(scan.ranges_m.size(), 720u);
  EXPECT_EQ(scan.stamp, 123);
  EXPECT_FLOAT_EQ(scan.angle_increment_rad, static_cast<float>(2 * M_PI / 720));
  const Eigen::Vector2d o = T_world_base * Eigen::Vector2d(0.2, 0.1);
  int pillar_beams = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = 0.7 + 0.3 + static_cast<double>(scan.AngleOf(i));
    const double pillar = OutsideBox(o, a, room.pillar_lo, room.pillar_hi);
    const double expected = std::min(InsideBox(o, a, 10, 6), pillar);
    pillar_beams += pillar < kInf;
    ASSERT_NEAR(static_cast<double>(scan.ranges_m[i]), expected, 1e-6) << "beam " << i;
  }
  EXPECT_GT(pillar_beams, 10);
}

TEST(LidarSimTest, NoReturnBeyondRangeAndBelowRangeMinReadsRangeMax) {
  const Room room = MakeRoom();
  LidarSettings ls;
  ls.beams = 181;
  ls.fov_rad = M_PI;
  ls.range_sigma_m = 0.0;
  ls.range_max_m = 4.0;
  ls.range_min_m = 0.5;
  LidarSim lidar(ls, 1);
  const Pose2 pose(0.3, 3.0, 0.0);  // facing +x: the far wall is 9.7 m away, the near one 0.3 m behind
  const LaserScan scan = lidar.Scan(0, pose, room.world, {});
  EXPECT_EQ(scan.ranges_m[90], 4.0f);  // straight ahead: beyond range_max
  EXPECT_FLOAT_EQ(scan.angle_min_rad, static_cast<float>(-M_PI / 2));
  // Beam 0 points at -90 deg: the wall y = 0 is 3 m away.
  EXPECT_NEAR(static_cast<double>(scan.ranges_m[0]), 3.0, 1e-6);
  // Nearly backwards (-89 deg): still 3/cos(1 deg).
  EXPECT_NEAR(static_cast<double>(scan.ranges_m[1]), 3.0 / std::cos(M_PI / 180), 1e-5);
  // A wall 0.3 m ahead is closer than range_min: no return.
  const LaserScan close = lidar.Scan(0, Pose2(9.7, 3.0, 0.0), room.world, {});
  EXPECT_EQ(close.ranges_m[90], 4.0f);
}

TEST(LidarSimTest, NoiseHasTheConfiguredSigmaAndDropoutsTheirRate) {
  const Room room = MakeRoom();
  LidarSettings ls;
  ls.beams = 1000;
  ls.fov_rad = 0.02;  // all beams at the far wall, about 7 m
  ls.range_sigma_m = 0.03;
  ls.dropout_probability = 0.1;
  LidarSim lidar(ls, 5);
  LidarSettings exact = ls;
  exact.range_sigma_m = 0.0;
  exact.dropout_probability = 0.0;
  LidarSim truth(exact, 5);
  const Pose2 pose(3.0, 3.0, 0.0);
  const LaserScan ref = truth.Scan(0, pose, room.world, {});
  double sum = 0, sum2 = 0;
  int valid = 0, dropped = 0;
  for (int k = 0; k < 20; ++k) {
    const LaserScan scan = lidar.Scan(0, pose, room.world, {});
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      if (scan.ranges_m[i] >= scan.range_max_m) {
        ++dropped;
        continue;
      }
      const double e = static_cast<double>(scan.ranges_m[i]) - static_cast<double>(ref.ranges_m[i]);
      sum += e;
      sum2 += e * e;
      ++valid;
    }
  }
  const double n = valid;
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.03, 0.05 * 0.03);
  EXPECT_NEAR(sum / n, 0.0, 4 * 0.03 / std::sqrt(n));
  EXPECT_NEAR(dropped / 20000.0, 0.1, 0.01);
}

TEST(LidarSimTest, PeopleOccludeExactlyTheBeamsThatHitTheirCircles) {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.waypoints = {{2.0, 3.0, 0.0, 0.0}};
  sc.robot.use_start_yaw = true;
  sc.robot.start_yaw_rad = 0.2;
  sc.lidar.beams = 1440;
  sc.lidar.fov_rad = 2 * M_PI;
  // Two people standing still (a one-point path, no speed spread).
  const Eigen::Vector2d centres[] = {{5.0, 3.5}, {2.5, 1.5}};
  for (const auto& c : centres) {
    PeopleGroup g;
    g.motion = "path";
    g.path = {c};
    g.speed_mps = 0.0;
    g.speed_sigma_mps = 0.0;
    g.radius_m = 0.3;
    sc.people.push_back(g);
  }
  auto result = Simulate(sc);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const LaserScan& scan = *result->log.All<LaserScan>().front();
  const Eigen::Vector2d o(2.0, 3.0);
  int occluded = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = 0.2 + static_cast<double>(scan.AngleOf(i));
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    double expected = InsideBox(o, a, 10, 6);
    bool hit = false;
    for (const auto& c : centres) {
      const Eigen::Vector2d w = c - o;
      const double along = u.dot(w);
      const double perp = std::abs(u.x() * w.y() - u.y() * w.x());
      if (along > 0 && perp < 0.3) {
        const double t = along - std::sqrt(0.09 - perp * perp);
        if (t < expected) {
          expected = t;
          hit = true;
        }
      }
    }
    occluded += hit;
    ASSERT_NEAR(static_cast<double>(scan.ranges_m[i]), expected, 1e-6) << "beam " << i << (hit ? " (person)" : "");
  }
  // Each person subtends 2 asin(0.3 / d): 11.3 and 21.9 degrees here, 4 beams a degree.
  EXPECT_GT(occluded, 120);
  EXPECT_LT(occluded, 145);
}

TEST(LidarSimTest, GridWorldsAreCastOnTheGrid) {
  OccupancyGrid grid(100, 60, 0.1, Pose2(0, 0, 0), OccupancyGrid::kFree);
  for (int iy = 0; iy < 60; ++iy) grid.Set(80, iy, OccupancyGrid::kOccupied);  // wall face at x = 8
  const World world = World::FromGrid(grid).value();
  LidarSettings ls;
  ls.beams = 3;
  ls.fov_rad = 0.2;
  ls.range_sigma_m = 0.0;
  LidarSim lidar(ls, 1);
  const LaserScan scan = lidar.Scan(0, Pose2(2.0, 3.0, 0.0), world, {});
  EXPECT_NEAR(static_cast<double>(scan.ranges_m[1]), 6.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(scan.ranges_m[0]), 6.0 / std::cos(0.1), 1e-5);
  EXPECT_TRUE(world.IsFree({2.0, 3.0}, 0.3));
  EXPECT_FALSE(world.IsFree({7.9, 3.0}, 0.3));
}

}  // namespace
}  // namespace locstudio
