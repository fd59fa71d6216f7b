#include "engine/mapping/log_odds_grid.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace locstudio {
namespace {

// One row of 1 m cells; the laser sits in the centre of cell (0, 1) facing +x.
LogOddsGrid Row(const LogOddsModel& m = {}) { return LogOddsGrid(10, 3, 1.0, Eigen::Vector2d::Zero(), m); }

LaserScan Beams(std::vector<float> ranges, float range_max = 20.0f) {
  LaserScan s;
  s.angle_min_rad = 0.0f;
  s.angle_increment_rad = 0.0f;  // every beam along +x
  s.range_min_m = 0.1f;
  s.range_max_m = range_max;
  s.ranges_m = std::move(ranges);
  return s;
}

const Pose2 kLaser(0.5, 1.5, 0.0);
const double kLHit = std::log(0.7 / 0.3);   // 0.847298
const double kLMiss = std::log(0.4 / 0.6);  // -0.405465
const double kLMin = std::log(0.12 / 0.88);
const double kLMax = std::log(0.97 / 0.03);

TEST(LogOddsGridTest, SingleBeamMissesCellsBeforeTheHitAndHitsTheEndpointCell) {
  LogOddsGrid g = Row();
  g.Integrate(Beams({5.0f}), kLaser);  // endpoint x = 5.5: cell 5
  for (int ix = 0; ix < 5; ++ix) {
    EXPECT_NEAR(g.LogOdds(ix, 1), kLMiss, 1e-6) << ix;
    EXPECT_EQ(g.Observations(ix, 1), 1) << ix;
  }
  EXPECT_NEAR(g.LogOdds(5, 1), kLHit, 1e-6);
  EXPECT_NEAR(g.Probability(5, 1), 0.7, 1e-6);
  for (int ix = 6; ix < 10; ++ix) EXPECT_EQ(g.Observations(ix, 1), 0) << ix;
  for (int ix = 0; ix < 10; ++ix) EXPECT_EQ(g.Observations(ix, 0) + g.Observations(ix, 2), 0) << ix;
  EXPECT_EQ(g.touched_cells().min(), Eigen::Vector2i(0, 1));
  EXPECT_EQ(g.touched_cells().max(), Eigen::Vector2i(5, 1));
}

TEST(LogOddsGridTest, CroppedKeepsTheTouchedCellsOnTheSameLatticeAndCanStillIntegrate) {
  LogOddsGrid g = Row();
  g.Integrate(Beams({3.0f}), kLaser);  // touches cells 0..3 of row 1
  const LogOddsGrid c = g.Cropped();
  ASSERT_EQ(c.width(), 4);
  ASSERT_EQ(c.height(), 1);
  EXPECT_EQ(c.origin(), Eigen::Vector2d(0.0, 1.0));
  for (int ix = 0; ix < 4; ++ix) {
    EXPECT_EQ(c.LogOdds(ix, 0), g.LogOdds(ix, 1)) << ix;
    EXPECT_EQ(c.Observations(ix, 0), g.Observations(ix, 1)) << ix;
  }
  EXPECT_EQ(c.touched_cells().min(), Eigen::Vector2i(0, 0));
  EXPECT_EQ(c.touched_cells().max(), Eigen::Vector2i(3, 0));
  EXPECT_EQ(c.scans_integrated(), 1u);
  // Integrating into the crop updates it like the original (the update
  // marks are re-created).
  LogOddsGrid more = c;
  more.Integrate(Beams({3.0f}), kLaser);
  g.Integrate(Beams({3.0f}), kLaser);
  for (int ix = 0; ix < 4; ++ix) EXPECT_EQ(more.LogOdds(ix, 0), g.LogOdds(ix, 1)) << ix;
  EXPECT_EQ(Row().Cropped().width(), 0);  // nothing touched: no cells
}

TEST(LogOddsGridTest, RepeatedScansAddLogOddsUntilTheClamp) {
  LogOddsGrid g = Row();
  for (int k = 1; k <= 10; ++k) {
    g.Integrate(Beams({5.0f}), kLaser);
    EXPECT_NEAR(g.LogOdds(2, 1), std::max(k * kLMiss, kLMin), 1e-5) << k;
    EXPECT_NEAR(g.LogOdds(5, 1), std::min(k * kLHit, kLMax), 1e-5) << k;
  }
  EXPECT_NEAR(g.Probability(2, 1), 0.12, 1e-6);
  EXPECT_NEAR(g.Probability(5, 1), 0.97, 1e-6);
}

TEST(LogOddsGridTest, TrinaryNeedsEnoughMissesForFreeAndOneHitForOccupied) {
  LogOddsGrid g = Row();
  g.Integrate(Beams({5.0f}), kLaser);
  OccupancyGrid once = g.ToOccupancyGrid();
  EXPECT_EQ(once.At(5, 1), OccupancyGrid::kOccupied);  // 0.7 >= 0.65
  EXPECT_EQ(once.At(2, 1), OccupancyGrid::kUnknown);   // 0.4 is between the thresholds
  EXPECT_EQ(once.At(7, 1), OccupancyGrid::kUnknown);   // never seen
  for (int k = 0; k < 3; ++k) g.Integrate(Beams({5.0f}), kLaser);
  // 4 misses: l = -1.62 -> p = 0.165 <= 0.196.
  EXPECT_EQ(g.ToOccupancyGrid().At(2, 1), OccupancyGrid::kFree);
  OccupancyThresholds percent;
  percent.trinary = false;
  const OccupancyGrid p = g.ToOccupancyGrid(percent);
  EXPECT_EQ(p.At(2, 1), static_cast<std::int8_t>(std::lround(100.0 / (1.0 + std::exp(-4 * kLMiss)))));
  EXPECT_EQ(p.At(5, 1), 97);
  EXPECT_EQ(p.At(7, 1), OccupancyGrid::kUnknown);
  OccupancyThresholds strict;
  strict.min_observations = 5;
  EXPECT_EQ(g.ToOccupancyGrid(strict).At(5, 1), OccupancyGrid::kUnknown);  // only 4 updates
}

TEST(LogOddsGridTest, HitWinsOverMissAndEachCellIsUpdatedOncePerScan) {
  LogOddsGrid g = Row();
  // Beam A ends in cell 3, beam B crosses it to cell 6.
  g.Integrate(Beams({3.0f, 6.0f}), kLaser);
  EXPECT_NEAR(g.LogOdds(3, 1), kLHit, 1e-6);
  EXPECT_NEAR(g.LogOdds(1, 1), kLMiss, 1e-6);  // crossed by both beams, updated once
  EXPECT_NEAR(g.LogOdds(4, 1), kLMiss, 1e-6);
  EXPECT_NEAR(g.LogOdds(6, 1), kLHit, 1e-6);
  EXPECT_EQ(g.Observations(3, 1), 1);
}

TEST(LogOddsGridTest, NoReturnMaxRangeAndInvalidReadingsFollowTheBeamRules) {
  {  // a no-return leaves the map untouched by default
    LogOddsGrid g = Row();
    g.Integrate(Beams({20.0f, 25.0f}), kLaser);
    EXPECT_TRUE(g.touched_cells().isEmpty());
    for (int ix = 0; ix < 10; ++ix) EXPECT_EQ(g.Observations(ix, 1), 0);
  }
  {  // ... or clears no_return_free_m: x in [0.5, 3.5] -> cells 0..3
    LogOddsModel m;
    m.no_return_free_m = 3.0;
    LogOddsGrid g = Row(m);
    g.Integrate(Beams({20.0f}), kLaser);
    for (int ix = 0; ix <= 3; ++ix) EXPECT_NEAR(g.LogOdds(ix, 1), kLMiss, 1e-6) << ix;
    EXPECT_EQ(g.Observations(4, 1), 0);
  }
  {  // beyond max_range: free up to it, no hit
    LogOddsModel m;
    m.max_range_m = 2.0;
    LogOddsGrid g = Row(m);
    g.Integrate(Beams({5.0f}), kLaser);
    for (int ix = 0; ix <= 2; ++ix) EXPECT_NEAR(g.LogOdds(ix, 1), kLMiss, 1e-6) << ix;
    EXPECT_EQ(g.Observations(5, 1), 0);
  }
  {  // below range_min, zero, NaN, inf: ignored
    LogOddsGrid g = Row();
    g.Integrate(Beams({0.05f, 0.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}),
                kLaser);
    EXPECT_TRUE(g.touched_cells().isEmpty());
  }
}

TEST(LogOddsGridTest, BeamsLeavingTheGridUpdateOnlyTheCellsInside) {
  LogOddsGrid g = Row();
  g.Integrate(Beams({15.0f}), kLaser);  // endpoint at x = 15.5, outside
  for (int ix = 0; ix < 10; ++ix) EXPECT_NEAR(g.LogOdds(ix, 1), kLMiss, 1e-6) << ix;
  // A laser far outside the grid does nothing (and does not crash).
  g.Integrate(Beams({5.0f}), Pose2(1e12, -1e12, 0.3));
  g.Integrate(Beams({5.0f}), Pose2(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_NEAR(g.LogOdds(0, 1), kLMiss, 1e-6);
}

TEST(LogOddsGridTest, DiagonalBeamVisitsEveryCellItCrosses) {
  LogOddsGrid g(10, 10, 1.0, Eigen::Vector2d::Zero(), {});
  LaserScan s = Beams({std::sqrt(2.0f) * 6.0f});
  s.angle_min_rad = static_cast<float>(M_PI / 4);
  g.Integrate(s, Pose2(0.3, 0.7, 0.0));  // from (0.3, 0.7) to (6.3, 6.7)
  // The segment y = x + 0.4 crosses, in order, cells (k, k) and (k, k+1).
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(g.Observations(k, k), 0) << k;
    EXPECT_GT(g.Observations(k, k + 1), 0) << k;
    EXPECT_EQ(g.Observations(k + 1, k), 0) << k;
  }
  EXPECT_NEAR(g.LogOdds(6, 6), kLHit, 1e-6);
}

TEST(LogOddsGridTest, GrowToContainKeepsCellsAtTheirMapPosition) {
  LogOddsGrid g = Row();
  g.Integrate(Beams({5.0f}), kLaser);
  ASSERT_TRUE(g.GrowToContain(Eigen::AlignedBox2d(Eigen::Vector2d(-3.2, -1.0), Eigen::Vector2d(12.0, 2.0)), 0.0));
  EXPECT_EQ(g.origin(), Eigen::Vector2d(-4.0, -1.0));
  EXPECT_EQ(g.width(), 16);
  EXPECT_EQ(g.height(), 4);
  EXPECT_NEAR(g.LogOdds(5 + 4, 1 + 1), kLHit, 1e-6);
  EXPECT_NEAR(g.LogOdds(0 + 4, 1 + 1), kLMiss, 1e-6);
  EXPECT_EQ(g.Observations(0, 0), 0);
  EXPECT_EQ(g.touched_cells().min(), Eigen::Vector2i(4, 2));
  // An empty grid is created around the box, snapped to the lattice.
  LogOddsGrid e(0, 0, 0.5, Eigen::Vector2d::Zero(), {});
  ASSERT_TRUE(e.GrowToContain(Eigen::AlignedBox2d(Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d(2.1, 1.0)), 0.5));
  EXPECT_EQ(e.origin(), Eigen::Vector2d(-0.5, -1.5));
  EXPECT_EQ(e.width(), 7);  // (2.6 - -0.5) / 0.5 = 6.2 cells, rounded up
  EXPECT_EQ(e.height(), 6);
  // Absurd boxes are refused.
  EXPECT_FALSE(e.GrowToContain(Eigen::AlignedBox2d(Eigen::Vector2d(-1e9, -1e9), Eigen::Vector2d(1e9, 1e9)), 0.0));
  EXPECT_EQ(e.width(), 7);
}

}  // namespace
}  // namespace locstudio
