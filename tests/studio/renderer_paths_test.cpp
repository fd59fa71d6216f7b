// One RenderScene drawn through both GL paths — OSMesa (RenderToImage, the
// batch reports) and the studio's MapView (a QOpenGLWidget under Xvfb,
// read back with grabFramebuffer) — gives the same picture.
//
// Tolerance: both are Mesa llvmpipe with 4x MSAA, but through different
// framebuffers (OSMesa's buffer vs the widget's FBO, then Qt's composition),
// so anti-aliased edges may differ slightly. We require a mean absolute
// difference below 2 grey levels (of 255) per channel and fewer than 1 % of
// the pixels differing by more than 24 levels in any channel.

#include <gtest/gtest.h>

#include <cmath>

#include <QImage>
#include <QTest>

#include "engine/render/render_to_image.h"
#include "tests/studio/test_scene.h"
#include "widgets/studio/map_view.h"

namespace locstudio {
namespace {

TEST(RendererPaths, OsMesaAndMapViewDrawTheSameScene) {
  constexpr int kW = 400, kH = 240;
  const OccupancyGrid grid = TestGrid();
  RenderScene scene = TestScene(&grid);
  scene.view_2d = FitView2D(scene, kW, kH);

  RenderScene offscreen = scene;
  auto osmesa = RenderToImage(offscreen, kW, kH);
  ASSERT_TRUE(osmesa.ok()) << osmesa.status().message();
  ASSERT_EQ(osmesa->channels, 3);

  MapView view;
  ASSERT_EQ(view.canvasKind(), "opengl") << "Xvfb with Mesa offers a 3.3 core context";
  view.setFixedSize(kW, kH);
  view.scene() = scene;
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  ASSERT_EQ(view.devicePixelRatioF(), 1.0);
  // fitView() is pending from construction: the view frames the same way.
  const QImage grabbed = view.grabFramebuffer().convertToFormat(QImage::Format_RGB888);
  ASSERT_TRUE(view.renderError().isEmpty()) << view.renderError().toStdString();
  ASSERT_EQ(grabbed.width(), kW);
  ASSERT_EQ(grabbed.height(), kH);

  double sum = 0.0;
  int large = 0;
  for (int y = 0; y < kH; ++y) {
    const uchar* row = grabbed.constScanLine(y);
    for (int x = 0; x < kW; ++x) {
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        const int a = osmesa->data[static_cast<std::size_t>((y * kW + x) * 3 + c)];
        const int d = std::abs(a - static_cast<int>(row[x * 3 + c]));
        sum += d;
        worst = std::max(worst, d);
      }
      if (worst > 24) ++large;
    }
  }
  const double mean = sum / (3.0 * kW * kH);
  const double large_fraction = static_cast<double>(large) / (kW * kH);
  std::printf("OSMesa vs MapView: mean |diff| %.3f levels, %.3f %% of pixels > 24 levels\n", mean,
              100 * large_fraction);
  if (mean >= 2.0 || large_fraction >= 0.01) {
    grabbed.save(QString::fromStdString(::testing::TempDir() + "/mapview.png"));
  }
  EXPECT_LT(mean, 2.0);
  EXPECT_LT(large_fraction, 0.01);
  // And the picture is not trivially empty: most pixels are map (not the
  // background), and some are the dark walls.
  int map_pixels = 0, dark = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const QColor c = grabbed.pixelColor(x, y);
      if (c != QColor(0xe8, 0xeb, 0xef)) ++map_pixels;
      if (c.lightness() < 80) ++dark;
    }
  }
  EXPECT_GT(map_pixels, kW * kH / 2);
  EXPECT_GT(dark, 200);
}

}  // namespace
}  // namespace locstudio
