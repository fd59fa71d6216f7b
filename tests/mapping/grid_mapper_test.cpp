#include "engine/mapping/grid_mapper.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/mapping/scan_simulation.h"

namespace locstudio {
namespace {

using testing::DrawWalls;
using testing::FillBox;

constexpr double kRes = 0.05;

// A 10 x 8 m room (walls 0.1 m thick at x 1..11, y 1..9) with a box and a
// wall stub, in a 12 x 10 m world.
OccupancyGrid Room() {
  OccupancyGrid world = testing::MakeFreeWorld(12.0, 10.0, kRes);
  DrawWalls(world, 1.0, 1.0, 11.0, 9.0, 0.1);
  FillBox(world, 4.0, 4.0, 5.0, 5.0);
  FillBox(world, 7.0, 7.6, 7.1, 9.0);
  return world;
}

struct RoomLog {
  SensorLog log;
  Trajectory truth;
  std::size_t scans = 0;
};

// Scans along a loop through the room from a laser mounted 0.2 m ahead of
// the base; the truth trajectory holds the base poses.
RoomLog MakeRoomLog(const OccupancyGrid& world) {
  RoomLog r;
  const std::vector<Pose2> path =
      testing::PathThrough({{2.5, 2.5}, {9.5, 2.5}, {9.5, 7.0}, {2.5, 7.0}, {2.5, 2.6}}, 0.25, 0.3);
  Rng rng(7);
  testing::ScanSimConfig sim;
  sim.noise_sigma_m = 0.01;
  const Pose2 mount(0.2, 0.0, 0.0);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Timestamp stamp = SecondsToStamp(0.1 * static_cast<double>(k));
    LaserScan scan = testing::SimulateScan(world, path[k] * mount, sim, &rng, stamp);
    scan.T_base_laser = mount;
    r.log.Add(scan);
    r.truth.Add(stamp, path[k]);
  }
  r.scans = path.size();
  return r;
}

// World cell of a map cell (both grids are on the same 0.05 m lattice).
Eigen::Vector2i WorldCell(const OccupancyGrid& map, int ix, int iy) {
  return {ix + static_cast<int>(std::lround(map.origin().x() / kRes)),
          iy + static_cast<int>(std::lround(map.origin().y() / kRes))};
}

bool AnyWithin1(const OccupancyGrid& g, int ix, int iy, std::int8_t value) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (g.InBounds(ix + dx, iy + dy) && g.At(ix + dx, iy + dy) == value) return true;
    }
  }
  return false;
}

class GridMapperRoomTest : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = Room();
    data_ = MakeRoomLog(world_);
    auto built = BuildGridMap(data_.log, data_.truth, GridMapperConfig{});
    ASSERT_TRUE(built.ok()) << built.status().ToString();
    result_ = std::move(*built);
  }
  OccupancyGrid world_;
  RoomLog data_;
  GridMapResult result_;
};

TEST_F(GridMapperRoomTest, WallSurfacesAreOccupiedWithinOneCell) {
  const OccupancyGrid& map = result_.grid;
  const int ox = static_cast<int>(std::lround(map.origin().x() / kRes));
  const int oy = static_cast<int>(std::lround(map.origin().y() / kRes));
  std::size_t surface = 0, found = 0;
  for (int wy = 0; wy < world_.height(); ++wy) {
    for (int wx = 0; wx < world_.width(); ++wx) {
      if (world_.At(wx, wy) != OccupancyGrid::kOccupied) continue;
      // Surface cells facing the room's inside (outer faces are never seen).
      bool faces_inside = false;
      for (const auto& d :
           {Eigen::Vector2i(1, 0), Eigen::Vector2i(-1, 0), Eigen::Vector2i(0, 1), Eigen::Vector2i(0, -1)}) {
        const Eigen::Vector2i n(wx + d.x(), wy + d.y());
        const Eigen::Vector2d c = world_.CellCenter(n.x(), n.y());
        if (world_.InBounds(n.x(), n.y()) && world_.At(n.x(), n.y()) == OccupancyGrid::kFree && c.x() > 1.1 &&
            c.x() < 10.9 && c.y() > 1.1 && c.y() < 8.9) {
          faces_inside = true;
        }
      }
      if (!faces_inside) continue;
      ++surface;
      if (AnyWithin1(map, wx - ox, wy - oy, OccupancyGrid::kOccupied)) ++found;
    }
  }
  ASSERT_GT(surface, 800u);  // 704 room wall cells, 80 box, 58 stub
  EXPECT_GE(static_cast<double>(found), 0.95 * static_cast<double>(surface)) << found << " / " << surface;
  // And what is occupied in the map is a wall (within one cell).
  std::size_t occupied = 0, on_wall = 0;
  for (int iy = 0; iy < map.height(); ++iy) {
    for (int ix = 0; ix < map.width(); ++ix) {
      if (map.At(ix, iy) != OccupancyGrid::kOccupied) continue;
      ++occupied;
      const Eigen::Vector2i w = WorldCell(map, ix, iy);
      if (AnyWithin1(world_, w.x(), w.y(), OccupancyGrid::kOccupied)) ++on_wall;
    }
  }
  EXPECT_GE(static_cast<double>(on_wall), 0.99 * static_cast<double>(occupied)) << on_wall << " / " << occupied;
}

TEST_F(GridMapperRoomTest, OpenSpaceIsFreeAndTheOutsideUnknown) {
  const OccupancyGrid& map = result_.grid;
  std::size_t open = 0, free = 0, occupied_open = 0, outside = 0, outside_known = 0;
  for (int iy = 0; iy < map.height(); ++iy) {
    for (int ix = 0; ix < map.width(); ++ix) {
      const Eigen::Vector2i w = WorldCell(map, ix, iy);
      const Eigen::Vector2d c = map.CellCenter(ix, iy);
      const bool inside = c.x() > 1.1 && c.x() < 10.9 && c.y() > 1.1 && c.y() < 8.9;
      const bool beyond = c.x() < 0.9 || c.x() > 11.1 || c.y() < 0.9 || c.y() > 9.1;
      if (inside && world_.InBounds(w.x(), w.y())) {
        bool near_wall = false;  // within 2 cells of an obstacle
        for (int dy = -2; dy <= 2 && !near_wall; ++dy) {
          for (int dx = -2; dx <= 2; ++dx) {
            if (world_.InBounds(w.x() + dx, w.y() + dy) && world_.At(w.x() + dx, w.y() + dy) != OccupancyGrid::kFree)
              near_wall = true;
          }
        }
        if (near_wall) continue;
        ++open;
        if (map.At(ix, iy) == OccupancyGrid::kFree) ++free;
        if (map.At(ix, iy) == OccupancyGrid::kOccupied) ++occupied_open;
      } else if (beyond) {
        ++outside;
        if (map.At(ix, iy) != OccupancyGrid::kUnknown) ++outside_known;
      }
    }
  }
  ASSERT_GT(open, 20000u);
  EXPECT_GE(static_cast<double>(free), 0.95 * static_cast<double>(open)) << free << " / " << open;
  EXPECT_EQ(occupied_open, 0u);
  ASSERT_GT(outside, 1000u);
  EXPECT_EQ(outside_known, 0u) << " of " << outside;
}

TEST_F(GridMapperRoomTest, ExtentIsTheMappedAreaPlusMarginOnTheResolutionLattice) {
  const OccupancyGrid& map = result_.grid;
  EXPECT_EQ(result_.scans_used, data_.scans);
  EXPECT_EQ(result_.scans_skipped, 0u);
  EXPECT_DOUBLE_EQ(map.resolution(), kRes);
  EXPECT_NEAR(map.origin().x() / kRes, std::round(map.origin().x() / kRes), 1e-9);
  EXPECT_NEAR(map.origin().y() / kRes, std::round(map.origin().y() / kRes), 1e-9);
  // Endpoints lie on the inner wall faces x = 1.1 / 10.9, y = 1.1 / 8.9
  // (+- noise and one cell); 1 m of margin around them.
  EXPECT_NEAR(map.origin().x(), 0.1, 0.1);
  EXPECT_NEAR(map.origin().y(), 0.1, 0.1);
  EXPECT_NEAR(map.WidthM(), 9.8 + 2.0, 0.15);
  EXPECT_NEAR(map.HeightM(), 7.8 + 2.0, 0.15);
  GridMapperConfig wide;
  wide.margin_m = 3.0;
  wide.resolution_m = 0.1;
  auto built = BuildGridMap(data_.log, data_.truth, wide);
  ASSERT_TRUE(built.ok());
  EXPECT_NEAR(built->grid.WidthM(), 9.8 + 6.0, 0.25);
  EXPECT_EQ(built->log_odds.width(), built->grid.width());
}

TEST_F(GridMapperRoomTest, SameInputGivesTheSameMapBitForBit) {
  auto again = BuildGridMap(data_.log, data_.truth, GridMapperConfig{});
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->grid == result_.grid);
  EXPECT_EQ(again->log_odds.log_odds(), result_.log_odds.log_odds());
}

TEST_F(GridMapperRoomTest, PercentOutputGivesProbabilitiesOfKnownCells) {
  GridMapperConfig config;
  config.output = "percent";
  auto built = BuildGridMap(data_.log, data_.truth, config);
  ASSERT_TRUE(built.ok());
  // Cell by cell: percent values agree with the trinary classification.
  const OccupancyGrid& percent = built->grid;
  const OccupancyGrid& trinary = result_.grid;
  ASSERT_EQ(percent.cells().size(), trinary.cells().size());
  std::size_t between = 0;
  for (std::size_t i = 0; i < percent.cells().size(); ++i) {
    const int p = percent.cells()[i], t = trinary.cells()[i];
    if (t == OccupancyGrid::kOccupied) {
      EXPECT_GE(p, 65) << i;
    }
    if (t == OccupancyGrid::kFree) {
      EXPECT_LE(p, 20) << i;
    }
    if (t == OccupancyGrid::kUnknown && p >= 0) {
      ++between;  // known, between the thresholds
      EXPECT_GT(p, 19) << i;
      EXPECT_LT(p, 66) << i;
    }
  }
  EXPECT_GT(between, 0u);
}

TEST_F(GridMapperRoomTest, ScansWithoutPoseOrOfAnotherLaserAreSkippedAndCounted) {
  Trajectory half;
  const std::size_t keep = data_.truth.size() / 2;
  for (std::size_t i = 0; i < keep; ++i) half.Add(data_.truth[i].stamp, data_.truth[i].pose);
  auto built = BuildGridMap(data_.log, half, GridMapperConfig{});
  ASSERT_TRUE(built.ok());
  EXPECT_EQ(built->scans_used, keep);
  EXPECT_EQ(built->scans_skipped, data_.scans - keep);

  GridMapperConfig rear;
  rear.laser = "rear";
  auto none = BuildGridMap(data_.log, data_.truth, rear);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("rear"), std::string::npos) << none.status().message();
}

TEST(GridMapperTest, ErrorsNameTheProblem) {
  SensorLog log;
  LaserScan scan;
  scan.range_max_m = 10.0f;
  scan.angle_increment_rad = 0.01f;
  scan.ranges_m = {1.0f, 2.0f};
  log.Add(scan);
  Trajectory empty;
  empty.name = "corrected";
  auto no_pose = BuildGridMap(log, empty, GridMapperConfig{});
  ASSERT_FALSE(no_pose.ok());
  EXPECT_NE(no_pose.status().message().find("corrected"), std::string::npos) << no_pose.status().message();

  Trajectory t;
  t.Add(0, Pose2());
  GridMapperConfig bad;
  bad.free_thresh = 0.7;
  auto invalid = BuildGridMap(log, t, bad);
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.status().message().find("mapping.free_thresh"), std::string::npos) << invalid.status().message();

  // Two poses a million metres apart: refused, not allocated.
  SensorLog far_log = log;
  LaserScan second = scan;
  second.stamp = SecondsToStamp(1.0);
  far_log.Add(second);
  Trajectory far;
  far.Add(0, Pose2());
  far.Add(SecondsToStamp(1.0), Pose2(1e6, 1e6, 0.0));
  auto huge = BuildGridMap(far_log, far, GridMapperConfig{});
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("cells"), std::string::npos) << huge.status().message();
}

}  // namespace
}  // namespace locstudio
