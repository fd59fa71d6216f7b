// BuildGridMap on real data: the Intel Research Lab (Seattle) log of the
// Radish repository, carmen/intel-corrected.log.gz (910 scans x 180 beams,
// FLASER poses SLAM-corrected), at 0.05 m.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/rng.h"
#include "engine/io/carmen_log.h"
#include "engine/io/format.h"
#include "engine/mapping/grid_mapper.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

// Fraction of the scan endpoints (hits within max_range) that have an
// occupied map cell within one cell: near 1 for a crisp map whose walls
// every scan agrees on, lower when poses are off and walls smear.
double EndpointConsistency(const SensorLog& log, const Trajectory& poses, const OccupancyGrid& map) {
  std::size_t hits = 0, on_wall = 0;
  log.ForEach<LaserScan>([&](const LaserScan& scan) {
    const auto pose = poses.At(scan.stamp, InterpolationMode::kSE2);
    if (!pose) return;
    const Pose2 T_map_laser = pose->ToPose2() * scan.T_base_laser;
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const double r = static_cast<double>(scan.ranges_m[i]);
      if (!(r > static_cast<double>(scan.range_min_m) && r < static_cast<double>(scan.range_max_m) && r < 30.0))
        continue;
      const double a = static_cast<double>(scan.AngleOf(i));
      const auto c = map.WorldToCell(T_map_laser * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
      if (!c) continue;
      ++hits;
      bool found = false;
      for (int dy = -1; dy <= 1 && !found; ++dy) {
        for (int dx = -1; dx <= 1 && !found; ++dx) {
          found =
              map.InBounds(c->x() + dx, c->y() + dy) && map.At(c->x() + dx, c->y() + dy) == OccupancyGrid::kOccupied;
        }
      }
      on_wall += found ? 1 : 0;
    }
  });
  return hits == 0 ? 0.0 : static_cast<double>(on_wall) / static_cast<double>(hits);
}

// Extent (m) along x and y holding the central 98 % of the occupied cells
// (a few stray hits through doors and windows lie far outside).
Eigen::Vector2d OccupiedExtent(const OccupancyGrid& map) {
  std::vector<double> xs, ys;
  for (int iy = 0; iy < map.height(); ++iy) {
    for (int ix = 0; ix < map.width(); ++ix) {
      if (map.At(ix, iy) != OccupancyGrid::kOccupied) continue;
      const Eigen::Vector2d c = map.CellCenter(ix, iy);
      xs.push_back(c.x());
      ys.push_back(c.y());
    }
  }
  if (xs.empty()) return Eigen::Vector2d::Zero();
  auto spread = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
    return at(0.99) - at(0.01);
  };
  return {spread(xs), spread(ys)};
}

TEST(GridMapperIntelTest, CorrectedPosesGiveACrispMapOfTheBuilding) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  auto log = ReadCarmenLog(testing::DataPath("carmen/intel-corrected.log.gz").string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const Trajectory corrected = GroundTruthTrajectory(*log);
  ASSERT_EQ(corrected.size(), 910u);
  auto built = BuildGridMap(*log, corrected, GridMapperConfig{});
  ASSERT_TRUE(built.ok()) << built.status().ToString();
  const OccupancyGrid& map = built->grid;
  EXPECT_EQ(built->scans_used, 910u);
  EXPECT_EQ(built->scans_skipped, 0u);
  // The lab is a square building about 30 m on a side (measured 28.8 x 28.8 m).
  const Eigen::Vector2d size = OccupiedExtent(map);
  EXPECT_GT(size.x(), 26.0);
  EXPECT_LT(size.x(), 32.0);
  EXPECT_GT(size.y(), 26.0);
  EXPECT_LT(size.y(), 32.0);
  const OccupancyGrid::CellCounts counts = map.Count();
  EXPECT_GT(counts.occupied, 5000u);
  EXPECT_LT(counts.occupied, 40000u);
  EXPECT_GT(counts.free, 10 * counts.occupied);
  // Crisp: the scans agree with the walls; smearing the poses by 10 cm / 1
  // degree makes the same map clearly worse (so the measure can fail).
  const double crisp = EndpointConsistency(*log, corrected, map);
  Trajectory smeared;
  Rng rng(5);
  for (const StampedPose& p : corrected) {
    const Pose2 q = p.pose.ToPose2();
    smeared.Add(p.stamp, Pose2(q.x() + rng.Gaussian(0, 0.1), q.y() + rng.Gaussian(0, 0.1),
                               q.yaw() + rng.Gaussian(0, M_PI / 180)));
  }
  auto blurred = BuildGridMap(*log, smeared, GridMapperConfig{});
  ASSERT_TRUE(blurred.ok());
  const double smeared_crisp = EndpointConsistency(*log, smeared, blurred->grid);
  ::testing::Test::RecordProperty("endpoint_consistency", std::to_string(crisp));
  ::testing::Test::RecordProperty("endpoint_consistency_smeared", std::to_string(smeared_crisp));
  EXPECT_GT(crisp, 0.9);
  EXPECT_LT(smeared_crisp, crisp - 0.1);
}

}  // namespace
}  // namespace locstudio
