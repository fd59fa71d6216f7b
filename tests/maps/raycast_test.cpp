#include "maps/raycast.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

OccupancyGrid Box() {
  // 10 m x 10 m at 0.1 m, walls on the border cells.
  OccupancyGrid g(100, 100, 0.1, Pose2(-5.0, -5.0, 0.0), OccupancyGrid::kFree);
  for (int i = 0; i < 100; ++i) {
    g.Set(i, 0, OccupancyGrid::kOccupied);
    g.Set(i, 99, OccupancyGrid::kOccupied);
    g.Set(0, i, OccupancyGrid::kOccupied);
    g.Set(99, i, OccupancyGrid::kOccupied);
  }
  return g;
}

TEST(RaycastTest, HitsAxisAlignedWallsAtTheirInnerFace) {
  const OccupancyGrid g = Box();
  // Inner faces at +-4.9 m.
  EXPECT_NEAR(CastRay(g, {0.0, 0.0}, 0.0, 20.0), 4.9, 1e-9);
  EXPECT_NEAR(CastRay(g, {0.0, 0.0}, M_PI, 20.0), 4.9, 1e-9);
  EXPECT_NEAR(CastRay(g, {1.05, 0.0}, M_PI / 2, 20.0), 4.9, 1e-9);
  EXPECT_NEAR(CastRay(g, {0.0, 2.0}, -M_PI / 2, 20.0), 6.9, 1e-9);
  // Diagonal: reaches the corner region at 4.9*sqrt(2) (within a cell).
  EXPECT_NEAR(CastRay(g, {0.0, 0.0}, M_PI / 4, 20.0), 4.9 * std::sqrt(2.0), 0.1);
  // An oblique ray to the right wall: 4.9 / cos(a).
  const double a = 0.3;
  EXPECT_NEAR(CastRay(g, {0.0, 0.0}, a, 20.0), 4.9 / std::cos(a), 1e-9);
}

TEST(RaycastTest, MaxRangeWhenNothingWithinRangeOrOutside) {
  const OccupancyGrid g = Box();
  EXPECT_DOUBLE_EQ(CastRay(g, {0.0, 0.0}, 0.0, 3.0), 3.0);
  EXPECT_DOUBLE_EQ(CastRay(g, {50.0, 50.0}, 0.0, 10.0), 10.0);
  // Starting outside and entering: hits the outer face.
  EXPECT_NEAR(CastRay(g, {-7.0, 0.0}, 0.0, 10.0), 2.0, 1e-9);
}

}  // namespace
}  // namespace locstudio
