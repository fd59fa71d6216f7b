// The map-change layer on hand-built worlds: scans cast in a world that
// differs from the map flag the difference (a wall the map lacks appears,
// a wall the world lost vanishes), and nothing else; a person walking
// through once is not a change, one standing all the time is.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/mapping/map_change.h"
#include "tests/mapping/scan_simulation.h"

namespace locstudio {
namespace {

using testing::DrawWalls;
using testing::FillBox;
using testing::MakeFreeWorld;
using testing::PathThrough;
using testing::ScanSimConfig;
using testing::SimulateScan;

constexpr double kRes = 0.05;

// A 10 x 6 m room with 0.1 m walls.
OccupancyGrid Room() {
  OccupancyGrid g = MakeFreeWorld(10.0, 6.0, kRes);
  DrawWalls(g, 0.0, 0.0, 10.0, 6.0, 0.1);
  return g;
}

void FillDisc(OccupancyGrid& g, const Eigen::Vector2d& c, double r) {
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      if ((g.CellCenter(ix, iy) - c).norm() <= r) g.Set(ix, iy, OccupancyGrid::kOccupied);
    }
  }
}

// The robot drives along y = 3 from x = 1 to 9 (0.1 m steps); `world_at`
// gives the world of scan k (of n).
MapChange Drive(const OccupancyGrid& map, const std::function<OccupancyGrid(int k, int n)>& world_at,
                const MapChangeConfig& config = {}) {
  const std::vector<Pose2> path = PathThrough({{1.0, 3.0}, {9.0, 3.0}}, 0.1, 0.1);
  ScanSimConfig sim;
  sim.beams = 360;
  sim.max_range_m = 12.0;
  sim.noise_sigma_m = 0.01;
  Rng rng(7);
  MapChangeDetector detector(map, config);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const OccupancyGrid world = world_at(static_cast<int>(k), static_cast<int>(path.size()));
    detector.AddScan(SimulateScan(world, path[k], sim, &rng), path[k]);
  }
  return detector.Result();
}

// Changed cells of `kind` inside [x0, x1] x [y0, y1], and outside it.
std::pair<int, int> Count(const MapChange& r, MapChangeKind kind, double x0, double y0, double x1, double y1) {
  int in = 0, out = 0;
  for (const MapChangeCell& c : r.cells) {
    const Eigen::Vector2d p = r.CellCenter(c);
    const bool inside = p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
    if (c.kind == kind && inside) {
      ++in;
    } else {
      ++out;
    }
  }
  return {in, out};
}

TEST(MapChangeTest, TheSameWorldAsTheMapHasNoChange) {
  const OccupancyGrid room = Room();
  const MapChange r = Drive(room, [&](int, int) { return room; });
  EXPECT_EQ(r.scans, 81u);
  EXPECT_GT(r.observed_cells, 5000u);
  EXPECT_TRUE(r.cells.empty()) << r.cells.size() << " cells flagged, first at " << r.CellCenter(r.cells[0]).transpose();
}

TEST(MapChangeTest, AWallTheMapLacksAppears) {
  const OccupancyGrid map = Room();
  OccupancyGrid world = map;
  FillBox(world, 4.0, 4.5, 6.0, 4.6);  // a 2 m wall across the room's upper half
  const MapChange r = Drive(map, [&](int, int) { return world; });
  // The wall's 80 cells (two rows of 40 along 2 m): the range noise spreads
  // the endpoints over both.
  const auto [in, out] = Count(r, MapChangeKind::kAppeared, 3.9, 4.4, 6.1, 4.7);
  EXPECT_GE(in, 70) << "of the wall's 80 cells";
  EXPECT_EQ(out, 0);
  EXPECT_EQ(r.appeared, static_cast<std::size_t>(in));
  EXPECT_EQ(r.vanished, 0u);
}

TEST(MapChangeTest, AWallRemovedFromTheWorldVanishes) {
  OccupancyGrid map = Room();
  FillBox(map, 4.0, 4.5, 6.0, 4.6);  // mapped, but gone (an opened door, a moved shelf)
  const OccupancyGrid world = Room();
  const MapChange r = Drive(map, [&](int, int) { return world; });
  const auto [in, out] = Count(r, MapChangeKind::kVanished, 3.9, 4.4, 6.1, 4.7);
  EXPECT_GE(in, 75) << "of the wall's 80 cells";
  EXPECT_EQ(out, 0);
  for (const MapChangeCell& c : r.cells) EXPECT_GE(c.ratio(), MapChangeConfig{}.ratio);
}

TEST(MapChangeTest, APersonWalkingThroughOnceIsNotAChangeButOneStandingIs) {
  const OccupancyGrid room = Room();
  // Walking along y = 4.5 from x = 9 to 1 while the robot drives the other way.
  const MapChange walking = Drive(room, [&](int k, int n) {
    OccupancyGrid w = room;
    FillDisc(w, {9.0 - 8.0 * k / (n - 1), 4.5}, 0.25);
    return w;
  });
  EXPECT_TRUE(walking.cells.empty()) << walking.cells.size() << " cells flagged";
  // The control: the same person standing at (5, 4.5) the whole time.
  const MapChange standing = Drive(room, [&](int, int) {
    OccupancyGrid w = room;
    FillDisc(w, {5.0, 4.5}, 0.25);
    return w;
  });
  const auto [in, out] = Count(standing, MapChangeKind::kAppeared, 4.7, 4.2, 5.3, 4.8);
  EXPECT_GE(in, 15);  // the lower half of the disc's rim
  EXPECT_EQ(out, 0);
}

TEST(MapChangeTest, MinObservationsAndBadConfigs) {
  const OccupancyGrid map = Room();
  OccupancyGrid world = map;
  FillBox(world, 4.0, 4.5, 6.0, 4.6);
  MapChangeConfig strict;
  strict.min_observations = 100000;  // never enough
  EXPECT_TRUE(Drive(
                  map, [&](int, int) { return world; }, strict)
                  .cells.empty());
  MapChangeConfig bad;
  bad.free_max = 70;
  EXPECT_NE(bad.Validate().message().find("free_max"), std::string::npos);
  bad = MapChangeConfig{};
  bad.ratio = 0.0;
  EXPECT_NE(bad.Validate().message().find("ratio"), std::string::npos);
  const auto empty = DetectMapChanges(*StreamOf(SensorLog{}), map, Trajectory{}, MapChangeConfig{});
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("no poses"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
