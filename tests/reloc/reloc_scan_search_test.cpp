// The LiDAR refinement of step 2 (engine/reloc/relocalizer.h): the full
// search from the configured grid finds a pose 0.25 m and 6 degrees from
// the rough one, the fine level alone (a recognized view's PnP pose) stays
// within one configured step of where it started and still improves the
// fit, and keeps a pose the scan already fits fully. A hand-built room with a pillar (no symmetry for the search to
// trade), a scan cast on its grid from the true pose. Then the pinned-pose
// rule's slide along a plain corridor's walls.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "engine/reloc/relocalizer.h"

namespace locstudio {
namespace {

constexpr double kResolution = 0.05;

// A 6 x 4 m room (its corner at the map's (0, 0)) with walls 0.2 m thick
// and a 0.4 x 0.6 m pillar off its centre.
std::shared_ptr<const OccupancyGrid> Room() {
  auto grid = std::make_shared<OccupancyGrid>(140, 100, kResolution, Pose2(-0.5, -0.5, 0.0), OccupancyGrid::kFree);
  for (int r = 0; r < grid->height(); ++r) {
    for (int c = 0; c < grid->width(); ++c) {
      const Eigen::Vector2d p = grid->CellCenter(c, r);
      const bool inside = p.x() >= 0.0 && p.x() < 6.0 && p.y() >= 0.0 && p.y() < 4.0;
      const bool walls = p.x() >= -0.2 && p.x() < 6.2 && p.y() >= -0.2 && p.y() < 4.2;
      const bool pillar = p.x() >= 4.0 && p.x() < 4.4 && p.y() >= 2.6 && p.y() < 3.2;
      if ((walls && !inside) || pillar) grid->Set(c, r, OccupancyGrid::kOccupied);
    }
  }
  return grid;
}

// 360 beams from `pose`, each marched in 1 cm steps to its first occupied cell.
LaserScan CastScan(const OccupancyGrid& grid, const Pose2& pose) {
  LaserScan scan;
  scan.angle_min_rad = static_cast<float>(-M_PI);
  scan.angle_increment_rad = static_cast<float>(2.0 * M_PI / 360.0);
  scan.range_min_m = 0.1f;
  scan.range_max_m = 10.0f;
  for (int k = 0; k < 360; ++k) {
    const double a =
        pose.yaw() + static_cast<double>(scan.angle_min_rad) + k * static_cast<double>(scan.angle_increment_rad);
    double r = 0.1;
    for (; r < 10.0; r += 0.01) {
      const auto cell = grid.WorldToCell(Eigen::Vector2d(pose.x() + r * std::cos(a), pose.y() + r * std::sin(a)));
      if (cell && grid.At(cell->x(), cell->y()) >= OccupancyGrid::kOccupied) break;
    }
    scan.ranges_m.push_back(static_cast<float>(r));
  }
  return scan;
}

std::shared_ptr<const HybridMap> OneKeyframeMap() {
  auto map = std::make_shared<HybridMap>();
  Keyframe kf;
  kf.gist.assign(kKeyframeGistSize, 0.5f);
  kf.gist[0] = 1.0f;
  map->keyframes.push_back(kf);
  return map;
}

TEST(RelocScanSearchTest, FullSearchFindsThePoseTheFineLevelStaysNearItsStart) {
  const auto grid = Room();
  const Pose2 truth(2.0, 1.5, 0.3);
  const LaserScan scan = CastScan(*grid, truth);
  RelocalizerConfig config;  // +-0.3 m by 0.1 m, +-8 by 4 degrees, then half steps
  auto reloc = Relocalizer::Create(OneKeyframeMap(), grid, config);
  ASSERT_TRUE(reloc.ok()) << reloc.status().ToString();

  const Pose2 rough(truth.x() + 0.25, truth.y() - 0.2, truth.yaw() + 0.1);
  const double rough_fit = (*reloc)->ScanFit(scan, rough);
  Scan2MapScore full;
  const Pose2 found = (*reloc)->RefineByScan(scan, rough, 0, &full);
  EXPECT_LT((found.translation() - truth.translation()).norm(), 0.06);
  EXPECT_LT(std::abs(AngleDiff(found.yaw(), truth.yaw())), 0.04);
  EXPECT_GT(full.mean(), 0.95);
  EXPECT_GT(full.mean(), rough_fit + 0.1);
  EXPECT_DOUBLE_EQ(full.mean(), (*reloc)->ScanFit(scan, found));

  // The fine level: half steps (0.05 m, 2 degrees), two either side.
  Scan2MapScore fine;
  const Pose2 near = (*reloc)->RefineByScan(scan, rough, 1, &fine);
  EXPECT_LE(std::abs(near.x() - rough.x()), 0.1 + 1e-9);
  EXPECT_LE(std::abs(near.y() - rough.y()), 0.1 + 1e-9);
  EXPECT_LE(std::abs(AngleDiff(near.yaw(), rough.yaw())), 0.07 + 1e-9);
  EXPECT_GT(fine.mean(), rough_fit);
  EXPECT_LT((near.translation() - truth.translation()).norm(), (rough.translation() - truth.translation()).norm());

  // A pose the scan already fits fully (within the hit radius of the
  // truth) is kept: nothing in reach fits better.
  const Pose2 close(truth.x() - 0.03, truth.y() + 0.02, truth.yaw() - 0.01);
  ASSERT_DOUBLE_EQ((*reloc)->ScanFit(scan, close), 1.0);
  Scan2MapScore at;
  const Pose2 kept = (*reloc)->RefineByScan(scan, close, 1, &at);
  EXPECT_DOUBLE_EQ(kept.x(), close.x());
  EXPECT_DOUBLE_EQ(kept.y(), close.y());
  EXPECT_DOUBLE_EQ(kept.yaw(), close.yaw());
  EXPECT_DOUBLE_EQ(at.mean(), 1.0);
}

// A straight corridor `length` x 2.2 m, its axis from `start` at `angle`
// rad, walls and ends 0.2 m thick, nothing on them.
std::shared_ptr<const OccupancyGrid> Corridor(const Eigen::Vector2d& start, double angle, double length) {
  const Eigen::Vector2d along(std::cos(angle), std::sin(angle)), across(-along.y(), along.x());
  const Eigen::Vector2d end = start + length * along;
  const Eigen::Vector2d lo = start.cwiseMin(end) - Eigen::Vector2d(2, 2),
                        hi = start.cwiseMax(end) + Eigen::Vector2d(2, 2);
  auto grid = std::make_shared<OccupancyGrid>(static_cast<int>((hi.x() - lo.x()) / kResolution),
                                              static_cast<int>((hi.y() - lo.y()) / kResolution), kResolution,
                                              Pose2(lo.x(), lo.y(), 0.0), OccupancyGrid::kFree);
  for (int r = 0; r < grid->height(); ++r) {
    for (int c = 0; c < grid->width(); ++c) {
      const Eigen::Vector2d d = grid->CellCenter(c, r) - start;
      const double u = d.dot(along), v = std::abs(d.dot(across));
      const bool band = u >= -0.2 && u <= length + 0.2 && v <= 1.3;
      const bool inside = u >= 0.0 && u <= length && v < 1.1;
      if (band && !inside) grid->Set(c, r, OccupancyGrid::kOccupied);
    }
  }
  return grid;
}

// The pinned-pose rule's slide (engine/reloc/relocalizer.h): the walls'
// direction comes from the scan, in the base frame; in the middle of a
// plain corridor longer than the LiDAR's reach the pose slid 0.3 m along
// it explains the same beams as the pose itself; with the corridor's end in
// range, or in a room, it loses many.
TEST(RelocScanSearchTest, TheSlideAlongACorridorFitsAsWellUntilItsEndIsInRange) {
  const double angle = 0.5236;  // 30 degrees
  const Eigen::Vector2d start(0.0, 0.0), along(std::cos(angle), std::sin(angle));
  const auto corridor = Corridor(start, angle, 40.0);
  RelocalizerConfig config;  // pin_shift 0.3 m, tie_margin 0.02
  auto reloc = Relocalizer::Create(OneKeyframeMap(), corridor, config);
  ASSERT_TRUE(reloc.ok()) << reloc.status().ToString();

  // 20 m from both ends (the scan reaches 10 m), heading 0.2 rad off the axis.
  const Eigen::Vector2d middle = start + 20.0 * along;
  const Pose2 mid(middle.x(), middle.y(), angle - 0.2);
  const LaserScan scan = CastScan(*corridor, mid);
  const std::optional<double> walls = ScanWallDirection(scan);
  ASSERT_TRUE(walls.has_value());
  EXPECT_NEAR(*walls, 0.2, 0.02);  // the axis in the base frame
  double direction = 0.0;
  const std::optional<int> lost = (*reloc)->SlideLostBeams(scan, mid, &direction);
  ASSERT_TRUE(lost.has_value());
  EXPECT_NEAR(std::abs(AngleDiff(direction, angle)), 0.0, 0.02);
  EXPECT_GT((*reloc)->ScanFit(scan, mid), 0.95);
  EXPECT_LT(*lost, config.pin_min_beams);
  // Across the corridor the same 0.3 m is a miss: the slide is along it.
  const Eigen::Vector2d across(-along.y(), along.x());
  EXPECT_LT((*reloc)->ScanFit(scan, Pose2(mid.x() + 0.3 * across.x(), mid.y() + 0.3 * across.y(), mid.yaw())), 0.8);

  // 4 m from the far end: the end wall pins it.
  const Eigen::Vector2d near_end = start + 36.0 * along;
  const Pose2 end_pose(near_end.x(), near_end.y(), angle);
  const LaserScan end_scan = CastScan(*corridor, end_pose);
  const std::optional<int> end_lost = (*reloc)->SlideLostBeams(end_scan, end_pose, &direction);
  ASSERT_TRUE(end_lost.has_value());
  EXPECT_GE(*end_lost, 15);  // the end wall, 2.2 m wide at 4 m: 31 beams of 360

  // The room with a pillar pins every pose.
  const auto room = Room();
  auto in_room = Relocalizer::Create(OneKeyframeMap(), room, config);
  ASSERT_TRUE(in_room.ok());
  const Pose2 truth(2.0, 1.5, 0.3);
  const LaserScan room_scan = CastScan(*room, truth);
  const std::optional<int> room_lost = (*in_room)->SlideLostBeams(room_scan, truth, &direction);
  ASSERT_TRUE(room_lost.has_value());
  EXPECT_GE(*room_lost, 60);

  // A scan without two neighbouring returns shows no walls.
  LaserScan empty = scan;
  for (float& r : empty.ranges_m) r = empty.range_max_m;
  EXPECT_FALSE(ScanWallDirection(empty).has_value());
  EXPECT_FALSE((*reloc)->SlideLostBeams(empty, mid, &direction).has_value());
}

}  // namespace
}  // namespace locstudio
