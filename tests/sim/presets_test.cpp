// The bundled presets in projects/: each loads, its bundled map is the one
// our rasterizer makes from its walls, and each has the character it is
// named for.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>

#include "engine/io/map_server.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

using sim_testing::PresetDir;
using sim_testing::PresetNames;

Scenario LoadPreset(const std::string& name) {
  auto sc = LoadScenarioFile((PresetDir(name) / "scenario.yaml").string());
  EXPECT_TRUE(sc.ok()) << name << ": " << sc.status().ToString();
  return sc.ok() ? *sc : Scenario{};
}

// Writes projects/<preset>/map.yaml + map.pgm from the walls. Run by hand
// after editing a preset's walls:
//   test_sim --gtest_also_run_disabled_tests --gtest_filter='*RegenerateBundledMaps'
TEST(PresetsTest, DISABLED_RegenerateBundledMaps) {
  for (const auto& name : PresetNames()) {
    const Scenario sc = LoadPreset(name);
    auto world = BuildWorld(sc);
    ASSERT_TRUE(world.ok()) << name << ": " << world.status().ToString();
    auto map = BuildMapGrid(sc, *world);
    ASSERT_TRUE(map.ok()) << name << ": " << map.status().ToString();
    const Status s = WriteMapServerMap((PresetDir(name) / "map.yaml").string(), *map);
    ASSERT_TRUE(s.ok()) << s.ToString();
  }
}

TEST(PresetsTest, BundledMapsAreTheRasterizedWalls) {
  for (const auto& name : PresetNames()) {
    const Scenario sc = LoadPreset(name);
    auto world = BuildWorld(sc);
    ASSERT_TRUE(world.ok()) << name << ": " << world.status().ToString();
    auto bundled = ReadMapServerMap((PresetDir(name) / "map.yaml").string());
    ASSERT_TRUE(bundled.ok()) << name << ": " << bundled.status().ToString();
    auto map = BuildMapGrid(sc, *world);
    ASSERT_TRUE(map.ok()) << name << ": " << map.status().ToString();
    EXPECT_TRUE(*bundled == *map) << name << ": regenerate with RegenerateBundledMaps";
  }
}

TEST(PresetsTest, EveryPresetSimulatesAndItsRobotStaysInFreeSpace) {
  for (const auto& name : PresetNames()) {
    Scenario sc = LoadPreset(name);
    sc.camera.enabled = false;  // the whole run; the camera is checked below on a short one
    auto r = Simulate(sc);
    ASSERT_TRUE(r.ok()) << name << ": " << r.status().ToString();
    const OccupancyGrid& g = r->world_grid;
    for (const GroundTruthPose* p : r->log.All<GroundTruthPose>()) {
      const auto cell = g.WorldToCell(p->T_world_base.translation().head<2>());
      ASSERT_TRUE(cell.has_value()) << name;
      ASSERT_EQ(g.At(cell->x(), cell->y()), OccupancyGrid::kFree) << name << " at " << p->stamp;
    }
    // The path is finished within the duration (nothing is cut short).
    EXPECT_LT(RobotMotion::Plan(sc).PathEndTime(), sc.settings.duration_s) << name;
  }
}

TEST(PresetsTest, DynamicCorridorHasTwoSixtyMetreCorridorsAndTenToTwentyPeople) {
  const Scenario sc = LoadPreset("dynamic-corridor");
  EXPECT_GE(sc.PeopleCount(), 10);
  EXPECT_LE(sc.PeopleCount(), 20);
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& w : sc.walls) {
    lo = lo.cwiseMin(w.a).cwiseMin(w.b);
    hi = hi.cwiseMax(w.a).cwiseMax(w.b);
  }
  // The building: the two corridors (62.4 m outside) and the rooms behind
  // their doors (2.5 m deep).
  EXPECT_NEAR(hi.x() - lo.x(), 64.9, 0.5);
  EXPECT_NEAR(hi.y() - lo.y(), 64.9, 0.5);
  // The robot drives both corridors end to end: about 60 m along x, then along y.
  ASSERT_EQ(sc.waypoints.size(), 3u);
  EXPECT_GE(std::abs(sc.waypoints[1].x_m - sc.waypoints[0].x_m), 59.0);
  EXPECT_GE(std::abs(sc.waypoints[2].y_m - sc.waypoints[1].y_m), 59.0);
  // The static corridor is the dynamic one's building as its map shows it:
  // its walls are the dynamic corridor's but the added ones, none changed.
  const Scenario still = LoadPreset("static-corridor");
  EXPECT_EQ(still.PeopleCount(), 0);
  std::vector<WallSegment> mapped;
  int added = 0, removed = 0;
  for (const auto& w : sc.walls) {
    added += w.change == WallChange::kAdded;
    removed += w.change == WallChange::kRemoved;
    if (w.change != WallChange::kAdded) mapped.push_back(w);
  }
  EXPECT_GE(added, 3);  // doors closed and carts put down since the map was made
  EXPECT_GE(removed, 3);
  ASSERT_EQ(still.walls.size(), mapped.size());
  for (std::size_t i = 0; i < mapped.size(); ++i) {
    EXPECT_EQ(still.walls[i].a, mapped[i].a);
    EXPECT_EQ(still.walls[i].b, mapped[i].b);
    EXPECT_EQ(still.walls[i].change, WallChange::kNone);
  }
  // And so the dynamic corridor's map is the static corridor's.
  auto dynamic_map = ReadMapServerMap((PresetDir("dynamic-corridor") / "map.yaml").string());
  auto static_map = ReadMapServerMap((PresetDir("static-corridor") / "map.yaml").string());
  ASSERT_TRUE(dynamic_map.ok() && static_map.ok());
  EXPECT_TRUE(*dynamic_map == *static_map);
}

TEST(PresetsTest, AChangedWallIsSeenByTheSensorsOrTheMapNotBoth) {
  const Scenario sc = LoadPreset("dynamic-corridor");
  auto world = BuildWorld(sc);
  ASSERT_TRUE(world.ok()) << world.status().ToString();
  auto map = BuildMapGrid(sc, *world);
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  for (const auto& w : sc.walls) {
    if (w.change == WallChange::kNone) continue;
    const Eigen::Vector2d mid = 0.5 * (w.a + w.b);
    const auto in_world = world->grid().WorldToCell(mid), in_map = map->WorldToCell(mid);
    ASSERT_TRUE(in_world && in_map);
    const bool world_occupied = world->grid().At(in_world->x(), in_world->y()) == OccupancyGrid::kOccupied;
    const bool map_occupied = map->At(in_map->x(), in_map->y()) == OccupancyGrid::kOccupied;
    EXPECT_EQ(world_occupied, w.change == WallChange::kAdded) << mid.transpose();
    EXPECT_EQ(map_occupied, w.change == WallChange::kRemoved) << mid.transpose();
  }
}

// How well a scan constrains a scan matcher in its weakest direction: the
// eigenvalues of the information matrix sum(n n^T) over the normals of the
// scan's line pieces (point-to-line ICP), smaller / larger. 0 = rank deficient.
double ConstraintRatio(const LaserScan& scan) {
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  Eigen::Vector2d prev;
  bool has_prev = false;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (scan.ranges_m[i] >= scan.range_max_m) {
      has_prev = false;
      continue;
    }
    const double a = static_cast<double>(scan.AngleOf(i)), r = static_cast<double>(scan.ranges_m[i]);
    const Eigen::Vector2d p(r * std::cos(a), r * std::sin(a));
    if (has_prev && (p - prev).norm() < 0.5) {
      const Eigen::Vector2d t = (p - prev).normalized();
      const Eigen::Vector2d n(-t.y(), t.x());
      info += n * n.transpose();
    }
    prev = p;
    has_prev = true;
  }
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(info).eigenvalues();
  return ev(0) / ev(1);
}

TEST(PresetsTest, LongCorridorScansAreRankDeficientAndOfficeScansAreNot) {
  Scenario corridor = LoadPreset("long-featureless-corridor");
  corridor.settings.duration_s = 60;
  corridor.camera.enabled = false;
  corridor.lidar.range_sigma_m = 0.0;  // exact geometry: noise would tilt the normals
  auto r = Simulate(corridor);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  for (const auto& w : r->walls) EXPECT_EQ(w.appearance, "plain");
  const LaserScan& mid = *r->log.All<LaserScan>()[500];  // 50 s: over 30 m from either end
  EXPECT_LT(ConstraintRatio(mid), 1e-9);
  Scenario office = LoadPreset("office-kidnap");
  office.settings.duration_s = 5;
  office.kidnaps.clear();
  office.lidar.range_sigma_m = 0.0;
  auto o = Simulate(office);
  ASSERT_TRUE(o.ok()) << o.status().ToString();
  EXPECT_GT(ConstraintRatio(*o->log.All<LaserScan>()[40]), 0.1);
}

TEST(PresetsTest, EveryPresetHasAThirtyHertzVgaCameraThatSeesTheWorld) {
  for (const auto& name : PresetNames()) {
    Scenario sc = LoadPreset(name);
    EXPECT_TRUE(sc.camera.enabled) << name;
    EXPECT_EQ(sc.camera.width, 640);
    EXPECT_EQ(sc.camera.height, 480);
    EXPECT_EQ(sc.camera.rate_hz, 30.0);
    sc.settings.duration_s = 0.5;
    sc.kidnaps.clear();
    auto r = Simulate(sc);
    ASSERT_TRUE(r.ok()) << name << ": " << r.status().ToString();
    ASSERT_EQ(r->log.Count(SensorKind::kRgbd), 16u) << name;
    // Most pixels have a depth reading (walls, floor and ceiling are within 10 m
    // or close to the view axis; only the far corridor is beyond max_depth).
    const Image& depth = **r->log.All<RgbdFrame>()[8]->Depth();
    const auto* raw = reinterpret_cast<const std::uint16_t*>(depth.data.data());
    std::size_t valid = 0;
    for (std::size_t i = 0; i < depth.data.size() / 2; ++i) valid += raw[i] != 0;
    EXPECT_GT(valid, depth.data.size() / 2 / 2) << name;
  }
}

TEST(PresetsTest, OfficeHasThreeKidnapsAndFastTexturelessDrivesFastPastMostlyPlainWalls) {
  const Scenario office = LoadPreset("office-kidnap");
  const RobotMotion motion = RobotMotion::Plan(office);
  ASSERT_EQ(motion.kidnaps().size(), 3u);
  for (const auto& k : motion.kidnaps()) {
    EXPECT_GT((k.T_world_base_before.translation() - k.T_world_base_after.translation()).norm(), 3.0);
  }
  const Scenario fast = LoadPreset("fast-textureless");
  const RobotMotion m = RobotMotion::Plan(fast);
  double v_max = 0, turning_speed_min = 1e9;
  for (double t = 5; t < m.PathEndTime() - 5; t += 0.01) {
    const MotionState st = m.StateAt(t);
    v_max = std::max(v_max, st.v_mps);
    if (std::abs(st.omega_rps) > 0.5) turning_speed_min = std::min(turning_speed_min, st.v_mps);
  }
  EXPECT_NEAR(v_max, 1.5, 1e-9);
  EXPECT_GE(turning_speed_min, 1.0);  // the turns are taken at speed, not in place
  auto world = BuildWorld(fast);
  ASSERT_TRUE(world.ok());
  // White walls with textured stretches, staggered, and a white stretch on
  // each straight.
  double plain_m = 0, textured_m = 0;
  int stretches = 0;
  for (const auto& w : world->walls()) {
    const double len = (w.b - w.a).norm();
    if (w.appearance == "plain") {
      plain_m += len;
    } else {
      textured_m += len;
      ++stretches;
      EXPECT_LE(len, 6.0) << "a stretch, not a whole wall";
    }
  }
  EXPECT_GE(stretches, 12);
  EXPECT_GT(textured_m, 0.3 * (plain_m + textured_m));
  EXPECT_LT(textured_m, 0.6 * (plain_m + textured_m));
  // The camera blurs in fast motion and loses depth on grazing and dark surfaces.
  EXPECT_GT(fast.camera.exposure_s, 0.0);
  EXPECT_GT(fast.camera.max_incidence_deg, 0.0);
  EXPECT_GT(fast.camera.dark_level, 0.0);
}

}  // namespace
}  // namespace locstudio
