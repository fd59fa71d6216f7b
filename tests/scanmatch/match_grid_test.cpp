#include "engine/scanmatch/match_grid.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/scanmatch/correlative_scan_matcher.h"
#include "engine/scanmatch/pose_refiner.h"
#include "engine/scanmatch/scan_points.h"
#include "tests/mapping/scan_simulation.h"

namespace locstudio {
namespace {

// A submap with one occupied cell: a 1 m grid with a single beam ending in
// cell (5, 5).
LogOddsGrid OneObstacle() {
  LogOddsGrid g(11, 11, 0.1, Eigen::Vector2d::Zero(), {});
  LaserScan s;
  s.angle_increment_rad = 0.0f;
  s.range_max_m = 10.0f;
  s.ranges_m = {0.5f};
  g.Integrate(s, Pose2(0.05, 0.55, 0.0));  // from cell (0, 5) to the centre of cell (5, 5)
  return g;
}

TEST(MatchGridTest, DistanceAndLikelihoodAroundAnObstacleCell) {
  MatchGridParams p;
  p.max_distance_m = 0.25;
  p.sigma_m = 0.1;
  p.padding_cells = 3;
  MatchGrid m;
  m.Build(OneObstacle(), p);
  EXPECT_EQ(m.obstacles(), 1u);
  // Touched cells x 0..5, y 5; plus radius 2 and padding 3 on each side.
  EXPECT_EQ(m.width(), 6 + 10);
  EXPECT_EQ(m.height(), 1 + 10);
  EXPECT_NEAR(m.origin().x(), -0.5, 1e-12);
  EXPECT_NEAR(m.origin().y(), 0.0, 1e-12);
  const int cx = 5 + 5, cy = 0 + 5;  // the obstacle in match-grid cells
  EXPECT_FLOAT_EQ(m.DistanceCell(cx, cy), 0.0f);
  EXPECT_FLOAT_EQ(m.LikelihoodCell(cx, cy), 1.0f);
  EXPECT_FLOAT_EQ(m.DistanceCell(cx + 1, cy), 0.1f);
  EXPECT_FLOAT_EQ(m.DistanceCell(cx + 1, cy + 1), static_cast<float>(0.1 * std::sqrt(2.0)));
  EXPECT_FLOAT_EQ(m.LikelihoodCell(cx, cy + 2), static_cast<float>(std::exp(-0.5 * 4.0)));
  EXPECT_FLOAT_EQ(m.DistanceCell(cx + 2, cy + 1), static_cast<float>(std::hypot(2.0, 1.0) * 0.1));  // 0.224
  EXPECT_FLOAT_EQ(m.DistanceCell(cx + 3, cy), 0.25f);                                               // truncated
  EXPECT_FLOAT_EQ(m.LikelihoodCell(cx + 3, cy), 0.0f);
  // Bilinear between centres: half-way from the obstacle to its right neighbour.
  const Eigen::Vector2d centre(0.55, 0.55);
  Eigen::Vector2d grad;
  EXPECT_NEAR(m.Distance(centre + Eigen::Vector2d(0.05, 0.0), &grad), 0.05, 1e-6);
  EXPECT_NEAR(grad.x(), 1.0, 1e-5);  // distance grows by 0.1 per 0.1 m
  EXPECT_NEAR(m.Distance(Eigen::Vector2d(100, 100), &grad), 0.25, 1e-12);
  EXPECT_EQ(grad, Eigen::Vector2d::Zero());
}

// Marks the cell containing (x, y) occupied (a 2 cm beam ending there).
void Hit(LogOddsGrid& g, double x, double y) {
  LaserScan s;
  s.angle_increment_rad = 0.0f;
  s.range_max_m = 10.0f;
  s.ranges_m = {0.02f};
  g.Integrate(s, Pose2(x, y - 0.02, M_PI / 2));
}

TEST(MatchGridTest, SurfacesAreFittedToTheObstacleNeighbourhood) {
  LogOddsGrid g(100, 100, 0.05, Eigen::Vector2d::Zero(), {});
  for (double x = 0.525; x < 2.5; x += 0.05) Hit(g, x, 1.01);  // a wall along y = 1
  for (double x = 3.0; x < 4.0; x += 0.25) Hit(g, x, 3.01);    // dots 0.25 m apart along y = 3
  Hit(g, 1.0, 4.0);                                            // a lone hit
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Hit(g, 4.01 + 0.05 * i, 1.01 + 0.05 * j);  // a 3 x 3 pillar
  }
  MatchGrid m;
  MatchGridParams p;
  p.normal_radius_m = 0.3;
  m.Build(g, p);
  const MatchGrid::Obstacle* wall = m.NearestObstacle({1.5, 1.05});
  ASSERT_NE(wall, nullptr);
  EXPECT_EQ(wall->surface, MatchGrid::Surface::kLine);
  EXPECT_NEAR(std::abs(wall->normal.y()), 1.0, 1e-9);
  EXPECT_NEAR(wall->point.y(), 1.025, 1e-9);  // centre row of the wall cells
  const MatchGrid::Obstacle* dots = m.NearestObstacle({3.5, 3.05});
  ASSERT_NE(dots, nullptr);
  EXPECT_EQ(dots->surface, MatchGrid::Surface::kLine);  // 3 dots within 0.3 m: still a line
  EXPECT_NEAR(std::abs(dots->normal.y()), 1.0, 1e-9);
  const MatchGrid::Obstacle* lone = m.NearestObstacle({1.0, 4.05});
  ASSERT_NE(lone, nullptr);
  EXPECT_EQ(lone->surface, MatchGrid::Surface::kIsolated);
  const MatchGrid::Obstacle* pillar = m.NearestObstacle({4.2, 1.05});
  ASSERT_NE(pillar, nullptr);
  EXPECT_EQ(pillar->surface, MatchGrid::Surface::kBlob);
  EXPECT_NEAR(pillar->point.x(), 4.075, 1e-9);  // the centroid of the 3 x 3 cells
  EXPECT_NEAR(pillar->point.y(), 1.075, 1e-9);
  EXPECT_EQ(m.NearestObstacle({1.5, 2.0}), nullptr);  // farther than max_distance from everything
}

// A cluttered test room and a scan in it.
struct Scene {
  OccupancyGrid world = testing::MakeFreeWorld(12.0, 10.0, 0.05);
  LogOddsGrid submap;
  MatchGrid grid;
  std::vector<Eigen::Vector2d> points;
  Pose2 truth{5.3, 4.1, 0.4};
  Scene() {
    testing::DrawWalls(world, 0.5, 0.5, 11.5, 9.5, 0.1);
    testing::FillBox(world, 2.0, 2.0, 3.0, 2.6);
    testing::FillBox(world, 8.0, 6.0, 8.2, 9.5);
    testing::FillBox(world, 7.0, 1.5, 9.0, 1.7);
    testing::ScanSimConfig sim;
    sim.noise_sigma_m = 0.01;
    Rng rng(3);
    const LaserScan scan = testing::SimulateScan(world, truth, sim, &rng);
    submap = LogOddsGrid(0, 0, 0.05, Eigen::Vector2d::Zero(), {0.55, 0.49, 0.1, 0.9, 30.0, 0.0});
    EXPECT_TRUE(submap.GrowToContain(*LogOddsGrid::ScanBounds(scan, truth, submap.model()), 1.0));
    submap.Integrate(scan, truth);
    MatchGridParams p;
    p.padding_cells = 2 * CorrelativeWindowCells(CorrelativeSearchParams{}, 0.05);
    grid.Build(submap, p);
    ScanToPoints(scan, 30.0, &points);
  }
};

TEST(CorrelativeScanMatcherTest, RecoversAPoseOffsetWithinTheWindow) {
  Scene s;
  const Pose2 predicted = s.truth * Pose2(0.12, -0.08, 0.06);
  CorrelativeScanMatcher matcher;
  const CorrelativeMatch m = matcher.Match(s.grid, s.points, predicted, CorrelativeSearchParams{});
  EXPECT_NEAR(m.T_map_base.x(), s.truth.x(), 0.05);
  EXPECT_NEAR(m.T_map_base.y(), s.truth.y(), 0.05);
  EXPECT_NEAR(AngleDiff(m.T_map_base.yaw(), s.truth.yaw()), 0.0, 0.01);
  EXPECT_GT(m.score, 0.6);
  EXPECT_GE(m.candidates, 1);
  // Far outside the window the best candidate scores much lower.
  const CorrelativeMatch off =
      matcher.Match(s.grid, s.points, s.truth * Pose2(1.0, 0.0, 0.0), CorrelativeSearchParams{});
  EXPECT_LT(off.score, 0.5 * m.score);
}

// The exhaustive search the branch and bound must agree with: every
// rotation k step, every whole-cell shift, weighted by the delta cost.
double ExhaustiveBestWeighted(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points, const Pose2& predicted,
                              const CorrelativeSearchParams& params, int* count) {
  std::vector<double> ranges;
  const CorrelativeRotations rot = CorrelativeSearchRotations(points, params, grid.resolution(), &ranges);
  const double res = grid.resolution();
  const int w = CorrelativeWindowCells(params, res);
  const Eigen::Vector2d t0 = (predicted.translation() - grid.origin()) / res;
  double best = -1.0;
  *count = 0;
  for (int ka = -rot.count; ka <= rot.count; ++ka) {
    const double dtheta = ka * rot.step;
    const double c = std::cos(predicted.yaw() + dtheta), s = std::sin(predicted.yaw() + dtheta);
    for (int dy = -w; dy <= w; ++dy) {
      for (int dx = -w; dx <= w; ++dx) {
        float sum = 0.0f;
        for (const Eigen::Vector2d& p : points) {
          const double ux = t0.x() + (c * p.x() - s * p.y()) / res;
          const double uy = t0.y() + (s * p.x() + c * p.y()) / res;
          if (!(ux >= w && uy >= w && ux < grid.width() - w && uy < grid.height() - w)) continue;
          sum += grid.LikelihoodCell(static_cast<int>(ux) + dx, static_cast<int>(uy) + dy);
        }
        ++*count;
        const double score = static_cast<double>(sum) / static_cast<double>(points.size());
        const double cost =
            std::hypot(dx, dy) * res * params.translation_cost_weight + std::abs(dtheta) * params.rotation_cost_weight;
        best = std::max(best, score * std::exp(-cost * cost));
      }
    }
  }
  return best;
}

TEST(CorrelativeScanMatcherTest, BranchAndBoundFindsTheExhaustiveMaximumScoringFewerCandidates) {
  Scene s;
  CorrelativeScanMatcher matcher;
  const Pose2 offsets[] = {Pose2(0.12, -0.08, 0.06), Pose2(-0.15, 0.1, -0.12), Pose2(0.0, 0.0, 0.0),
                           Pose2(0.19, 0.19, 0.19), Pose2(0.6, -0.4, 0.3)};
  CorrelativeSearchParams strong_cost;
  strong_cost.translation_cost_weight = 5.0;  // the cost decides between candidates
  strong_cost.rotation_cost_weight = 3.0;
  for (const CorrelativeSearchParams& params : {CorrelativeSearchParams{}, strong_cost}) {
    for (const Pose2& offset : offsets) {
      const Pose2 predicted = s.truth * offset;
      int exhaustive = 0;
      const double expected = ExhaustiveBestWeighted(s.grid, s.points, predicted, params, &exhaustive);
      const CorrelativeMatch m = matcher.Match(s.grid, s.points, predicted, params);
      EXPECT_DOUBLE_EQ(m.weighted_score, expected) << offset.x() << " " << offset.y() << " " << offset.yaw();
      EXPECT_LT(m.candidates, exhaustive / 4);  // the bound prunes most of the window
    }
  }
}

TEST(MatchGridTest, SearchLevelsHoldTheBlockMaximaOfTheLikelihood) {
  MatchGridParams p;
  p.max_distance_m = 0.25;
  p.sigma_m = 0.1;
  p.padding_cells = 3;  // a window of 1 cell each way: 3 candidates, levels 1 and 2 (blocks 2 and 4)
  MatchGrid m;
  m.Build(OneObstacle(), p);
  ASSERT_EQ(m.max_level(), 2);
  EXPECT_EQ(m.MaxLevelData(0), m.likelihood_data());
  for (int level = 1; level <= 2; ++level) {
    const int k = 1 << level;
    const float* data = m.MaxLevelData(level);
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) {
        float expected = 0.0f;  // cells past the grid count 0
        for (int by = y; by < std::min(y + k, m.height()); ++by) {
          for (int bx = x; bx < std::min(x + k, m.width()); ++bx) {
            expected = std::max(expected, m.LikelihoodCell(bx, by));
          }
        }
        ASSERT_EQ(data[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width()) + static_cast<std::size_t>(x)],
                  expected)
            << level << " " << x << " " << y;
      }
    }
  }
  // The obstacle cell (10, 5) has likelihood 1: the level-2 blocks holding it are 1.
  EXPECT_FLOAT_EQ(m.MaxLevelData(2)[5 * m.width() + 7], 1.0f);
  EXPECT_LT(m.MaxLevelData(2)[5 * m.width() + 11], 1.0f);
}

TEST(PoseRefinerTest, ConvergesFromAFewCentimetresWithAWellConditionedHessian) {
  Scene s;
  const Pose2 start = s.truth * Pose2(0.03, -0.02, 0.015);
  PoseRefineParams p;
  p.prior_translation_sigma_m = 10.0;  // practically no prior
  p.prior_rotation_sigma_rad = 10.0;
  const PoseRefineResult r = RefinePose(s.grid, s.points, start, start, p);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.iterations, p.max_iterations);
  EXPECT_NEAR(r.T_map_base.x(), s.truth.x(), 0.01);
  EXPECT_NEAR(r.T_map_base.y(), s.truth.y(), 0.01);
  EXPECT_NEAR(AngleDiff(r.T_map_base.yaw(), s.truth.yaw()), 0.0, 0.003);
  EXPECT_GT(r.inliers, 300);
  EXPECT_LT(r.rms_residual_m, 0.03);
  EXPECT_GT(DegeneracyRatio(r.scan_information), 0.2);
  // A strong prior holds the pose at the prior instead.
  p.prior_translation_sigma_m = 1e-4;
  p.prior_rotation_sigma_rad = 1e-5;
  const PoseRefineResult held = RefinePose(s.grid, s.points, start, start, p);
  EXPECT_NEAR(held.T_map_base.x(), start.x(), 1e-3);
  EXPECT_NEAR(held.T_map_base.yaw(), start.yaw(), 1e-4);
}

}  // namespace
}  // namespace locstudio
