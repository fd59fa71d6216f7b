#include "maps/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/rng.h"

namespace locstudio {
namespace {

TEST(DistanceFieldTest, MatchesBruteForceOnARandomGrid) {
  OccupancyGrid g(37, 23, 0.1, Pose2(1.0, -2.0, 0.0), OccupancyGrid::kFree);
  Rng rng(3);
  for (int k = 0; k < 25; ++k) {
    g.Set(static_cast<int>(rng.UniformInt(0, 36)), static_cast<int>(rng.UniformInt(0, 22)), OccupancyGrid::kOccupied);
  }
  g.Set(3, 3, OccupancyGrid::kUnknown);
  const DistanceField f(g, 1.5);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      double best = 1e9;
      for (int jy = 0; jy < g.height(); ++jy) {
        for (int jx = 0; jx < g.width(); ++jx) {
          if (g.At(jx, jy) == OccupancyGrid::kOccupied) best = std::min(best, std::hypot(ix - jx, iy - jy) * 0.1);
        }
      }
      ASSERT_NEAR(f.AtCell(ix, iy), std::min(best, 1.5), 1e-5) << ix << "," << iy;
    }
  }
  EXPECT_TRUE(f.IsUnknownCell(3, 3));
  EXPECT_FLOAT_EQ(f.At({-100.0, 0.0}), 1.5f);
}

TEST(DistanceFieldTest, EmptyGridIsMaxDistanceEverywhere) {
  OccupancyGrid g(5, 4, 0.5, Pose2(), OccupancyGrid::kFree);
  const DistanceField f(g, 2.0);
  EXPECT_FLOAT_EQ(f.AtCell(2, 2), 2.0f);
  const DistanceField none(OccupancyGrid(), 2.0);
  EXPECT_EQ(none.width(), 0);
}

TEST(DistanceFieldTest, AtUsesTheGridOriginRotation) {
  OccupancyGrid g(10, 10, 1.0, Pose2(0, 0, M_PI / 2), OccupancyGrid::kFree);
  g.Set(0, 5, OccupancyGrid::kOccupied);  // grid (0.5, 5.5) -> map (-5.5, 0.5)
  const DistanceField f(g, 20.0);
  EXPECT_NEAR(f.At({-5.5, 0.5}), 0.0, 1e-6);
  EXPECT_NEAR(f.At({-5.5, 3.5}), 3.0, 1e-6);
}

}  // namespace
}  // namespace locstudio
