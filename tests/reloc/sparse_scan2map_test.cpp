// The sparse Scan2Map score, Eq. 4 of the relocalization paper (Sec. 6.2,
// Fig. 6), on hand-built scans: which beams are checked (the interval in
// open space, every beam while they hit), the score as the sum of the hit
// cells' occupancy, beams without a return, the hit radius and the laser's
// mounting.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/reloc/sparse_scan2map.h"

namespace locstudio {
namespace {

// A 10 x 10 m free map at 0.1 m, origin (-5, -5), one occupied cell
// covering x in [2.0, 2.1), y in [0, 0.1) with `value`.
OccupancyGrid OneCellMap(std::int8_t value = OccupancyGrid::kOccupied) {
  OccupancyGrid map(100, 100, 0.1, Pose2(-5.0, -5.0, 0.0), OccupancyGrid::kFree);
  map.Set(70, 50, value);
  return map;
}

// 20 beams all along +x (angle increment 0), so each beam's range alone
// says where it ends: 2.05 m (on the occupied cell) for the beams in
// `hits`, 1.05 m (free) for the others.
LaserScan ScanHitting(const std::vector<int>& hits) {
  LaserScan scan;
  scan.angle_min_rad = 0.0f;
  scan.angle_increment_rad = 0.0f;
  scan.range_min_m = 0.1f;
  scan.range_max_m = 10.0f;
  scan.ranges_m.assign(20, 1.05f);
  for (int k : hits) scan.ranges_m[static_cast<std::size_t>(k)] = 2.05f;
  return scan;
}

const Pose2 kBase(0.0, 0.05, 0.0);  // endpoints in the cells' middle row

SparseScan2MapConfig Exact(int interval) {
  SparseScan2MapConfig c;
  c.beam_interval = interval;
  c.hit_radius_cells = 0;
  return c;
}

TEST(SparseScan2MapTest, ChecksAtTheIntervalAndDenselyWhileBeamsHit) {
  const OccupancyGrid map = OneCellMap();
  // Interval 4, hits at 4-7 and 13: checked 0 (miss), 4, 5, 6, 7 (hits),
  // 8 (miss), 12 (miss), 16 (miss); beam 13 is never looked at.
  const Scan2MapScore s = SparseScan2MapScore(ScanHitting({4, 5, 6, 7, 13}), kBase, map, Exact(4));
  EXPECT_EQ(s.beams, 20u);
  EXPECT_EQ(s.checked, 8u);
  EXPECT_EQ(s.hits, 4u);
  EXPECT_DOUBLE_EQ(s.score, 4.0);
  EXPECT_DOUBLE_EQ(s.mean(), 0.5);
  // Every beam (the dense Scan2Map): all 20 checked, all 5 hits.
  const Scan2MapScore dense = SparseScan2MapScore(ScanHitting({4, 5, 6, 7, 13}), kBase, map, Exact(1));
  EXPECT_EQ(dense.checked, 20u);
  EXPECT_EQ(dense.hits, 5u);
  EXPECT_DOUBLE_EQ(dense.score, 5.0);
  // A fixed interval of 4 alone would have counted one of the wall's four
  // beams (beam 4); the sparse score counts the whole wall: Fig. 6's point.
}

TEST(SparseScan2MapTest, TheScoreIsTheHitCellsOccupancy) {
  const Scan2MapScore s = SparseScan2MapScore(ScanHitting({0, 1}), kBase, OneCellMap(80), Exact(4));
  EXPECT_EQ(s.hits, 2u);
  EXPECT_NEAR(s.score, 1.6, 1e-12);  // 2 x 0.80
  // Below occupied_min the cell is not an obstacle.
  const Scan2MapScore low = SparseScan2MapScore(ScanHitting({0, 1}), kBase, OneCellMap(50), Exact(4));
  EXPECT_EQ(low.hits, 0u);
  EXPECT_EQ(low.score, 0.0);
}

TEST(SparseScan2MapTest, BeamsWithoutAReturnOrOffTheMapDoNotHit) {
  const OccupancyGrid map = OneCellMap();
  LaserScan scan = ScanHitting({0, 1, 2});
  scan.ranges_m[1] = 10.0f;  // range_max: no return
  scan.ranges_m[2] = std::numeric_limits<float>::quiet_NaN();
  const Scan2MapScore s = SparseScan2MapScore(scan, kBase, map, Exact(4));
  // 0 hits, 1 misses, then the interval: 5, 9, 13, 17.
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.checked, 6u);
  const Scan2MapScore off = SparseScan2MapScore(ScanHitting({0}), Pose2(20.0, 0.05, 0.0), map, Exact(4));
  EXPECT_EQ(off.hits, 0u);
  EXPECT_EQ(SparseScan2MapScore(ScanHitting({0}), kBase, OccupancyGrid(), Exact(4)).checked, 0u);
}

TEST(SparseScan2MapTest, HitRadiusAndLaserMounting) {
  const OccupancyGrid map = OneCellMap();
  // The endpoint one cell short of the obstacle (x = 1.95): a hit only
  // with a radius of a cell.
  LaserScan scan = ScanHitting({});
  scan.ranges_m.assign(20, 1.95f);
  SparseScan2MapConfig c = Exact(1);
  EXPECT_EQ(SparseScan2MapScore(scan, kBase, map, c).hits, 0u);
  c.hit_radius_cells = 1;
  EXPECT_EQ(SparseScan2MapScore(scan, kBase, map, c).hits, 20u);
  // The laser 0.5 m ahead of the base: 1.55 m from it ends on the cell.
  LaserScan mounted = ScanHitting({});
  mounted.ranges_m.assign(20, 1.55f);
  mounted.T_base_laser = Pose2(0.5, 0.0, 0.0);
  EXPECT_EQ(SparseScan2MapScore(mounted, kBase, map, Exact(1)).hits, 20u);
}

TEST(SparseScan2MapTest, BadConfigsAreRefused) {
  SparseScan2MapConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.beam_interval = 0;
  EXPECT_FALSE(c.Validate().ok());
  c = {};
  c.hit_radius_cells = -1;
  EXPECT_FALSE(c.Validate().ok());
}

// A room of occupied walls, a fanned scan from inside it with some beams
// without a return, scored at poses around the scan's own: the endpoints
// computed once (ScanEndpoints, the LiDAR search's) give the same score, to
// the bit, as the scan itself.
TEST(SparseScan2MapTest, EndpointsComputedOnceScoreAsTheScan) {
  OccupancyGrid map(100, 100, 0.1, Pose2(-5.0, -5.0, 0.3), OccupancyGrid::kFree);
  for (int i = 10; i < 90; ++i) {
    map.Set(i, 10, 90), map.Set(i, 89, OccupancyGrid::kOccupied);
    map.Set(10, i, 70), map.Set(89, i, OccupancyGrid::kOccupied);
  }
  LaserScan scan;
  scan.angle_min_rad = -3.0f;
  scan.angle_increment_rad = 0.0174f;
  scan.range_min_m = 0.1f;
  scan.range_max_m = 5.0f;
  scan.T_base_laser = Pose2(0.2, -0.05, 0.01);
  for (int k = 0; k < 345; ++k) {
    scan.ranges_m.push_back(k % 17 == 0 ? std::numeric_limits<float>::infinity()
                                        : 3.0f + 0.9f * static_cast<float>(std::sin(0.05 * k)));
  }
  const ScanEndpoints endpoints = ScanEndpointsOf(scan);
  SparseScan2MapConfig config;  // interval 8, radius 1
  int compared = 0;
  for (double dx = -0.3; dx <= 0.3; dx += 0.1) {
    for (double dyaw = -0.14; dyaw <= 0.14; dyaw += 0.07) {
      const Pose2 pose(0.1 + dx, -0.2 + 0.5 * dx, 0.4 + dyaw);
      const Scan2MapScore a = SparseScan2MapScore(scan, pose, map, config);
      const Scan2MapScore b = SparseScan2MapScore(endpoints, pose, map, config);
      EXPECT_EQ(a.score, b.score);
      EXPECT_EQ(a.checked, b.checked);
      EXPECT_EQ(a.hits, b.hits);
      EXPECT_EQ(a.beams, b.beams);
      compared += a.hits > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 20);  // the poses see the walls
}

}  // namespace
}  // namespace locstudio
