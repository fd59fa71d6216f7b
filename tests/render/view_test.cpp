#include "engine/render/view.h"

#include <gtest/gtest.h>

#include "engine/render/render_scene.h"

namespace locstudio {
namespace {

TEST(View2DTest, WorldToPixelPutsTheCentreMidImageAndYDown) {
  View2D v;
  v.center = {5.0, 5.0};
  v.m_per_px = 0.05;
  EXPECT_TRUE(v.WorldToPixel({5.0, 5.0}, 200, 100).isApprox(Eigen::Vector2d(100, 50)));
  EXPECT_TRUE(v.WorldToPixel({7.0, 7.0}, 200, 100).isApprox(Eigen::Vector2d(140, 10)));
  EXPECT_TRUE(v.PixelToWorld({140, 10}, 200, 100).isApprox(Eigen::Vector2d(7.0, 7.0)));
}

TEST(View2DTest, ViewProjectionAgreesWithWorldToPixel) {
  View2D v;
  v.center = {-3.0, 2.0};
  v.m_per_px = 0.2;
  const Eigen::Vector3d p(1.0, -4.0, 0.0);
  const auto pix = ProjectToPixel(v.ViewProjection(320, 240), p, 320, 240);
  ASSERT_TRUE(pix.has_value());
  EXPECT_TRUE(pix->isApprox(v.WorldToPixel(p.head<2>(), 320, 240)));
}

TEST(OrbitCameraTest, TargetProjectsToTheImageCentreAndBehindIsRejected) {
  OrbitCamera cam;
  cam.target = {2.0, 3.0, 0.5};
  cam.distance_m = 10.0;
  const Eigen::Matrix4d vp = cam.ViewProjection(400, 300);
  const auto pix = ProjectToPixel(vp, cam.target, 400, 300);
  ASSERT_TRUE(pix.has_value());
  EXPECT_NEAR(pix->x(), 200.0, 1e-9);
  EXPECT_NEAR(pix->y(), 150.0, 1e-9);
  // A point above the target appears above it on screen (z is up).
  const auto above = ProjectToPixel(vp, cam.target + Eigen::Vector3d(0, 0, 1), 400, 300);
  ASSERT_TRUE(above.has_value());
  EXPECT_LT(above->y(), 150.0);
  const Eigen::Vector3d behind = cam.Eye() + (cam.Eye() - cam.target);
  EXPECT_FALSE(ProjectToPixel(vp, behind, 400, 300).has_value());
  EXPECT_NEAR((cam.Eye() - cam.target).norm(), 10.0, 1e-9);
}

TEST(FitView2DTest, FitsKnownCellsAndTrajectoriesWithMargins) {
  // Known cells only in [20, 40) x [10, 30) of a 0.5 m grid: map 10..20 x 5..15.
  OccupancyGrid grid(100, 100, 0.5, Pose2(0, 0, 0));
  for (int iy = 10; iy < 30; ++iy) {
    for (int ix = 20; ix < 40; ++ix) grid.Set(ix, iy, OccupancyGrid::kFree);
  }
  RenderScene scene;
  scene.grid = &grid;
  const View2D v = FitView2D(scene, 120, 120, 10);
  EXPECT_TRUE(v.center.isApprox(Eigen::Vector2d(15.0, 10.0)));
  EXPECT_NEAR(v.m_per_px, 10.0 / 100.0, 1e-12);
  // A trajectory reaching x = 40 widens the box to 10 .. 40.
  scene.trajectories.push_back({"t", {{40.0, 10.0}}, Rgba{}, 2.0f});
  const View2D w = FitView2D(scene, 120, 120, 10);
  EXPECT_NEAR(w.m_per_px, 30.0 / 100.0, 1e-12);
  EXPECT_NEAR(w.center.x(), 25.0, 1e-12);
}

TEST(FitView2DTest, EmptySceneGivesTheDefaultView) {
  const View2D v = FitView2D(RenderScene{}, 100, 100);
  EXPECT_GT(v.m_per_px, 0.0);
  EXPECT_TRUE(v.center.allFinite());
}

TEST(PaletteTest, HexAndPaletteGiveTheExpectedColours) {
  const Rgba c = Rgba::Hex(0xff8000, 0.5f);
  EXPECT_FLOAT_EQ(c.r, 1.0f);
  EXPECT_FLOAT_EQ(c.g, 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(c.b, 0.0f);
  EXPECT_FLOAT_EQ(c.a, 0.5f);
  EXPECT_FLOAT_EQ(PaletteColor(10).r, PaletteColor(0).r);
  EXPECT_NE(PaletteColor(0).r, PaletteColor(1).r);
}

}  // namespace
}  // namespace locstudio
