// The LiDAR refinement of step 2 (engine/reloc/relocalizer.h): the full
// search from the configured grid finds a pose 0.25 m and 6 degrees from
// the rough one, the fine level alone (a recognized view's PnP pose) stays
// within one configured step of where it started and still improves the
// fit, and keeps a pose the scan already fits fully. A hand-built room with a pillar (no symmetry for the search to
// trade), a scan cast on its grid from the true pose.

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

}  // namespace
}  // namespace locstudio
