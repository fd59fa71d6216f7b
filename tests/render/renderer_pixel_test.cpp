// Pixel-exact checks of the renderer on tiny hand-computed scenes.
//
// The standard scene: a 100 x 100-cell grid, 0.1 m cells, origin (0, 0):
// free everywhere, occupied cells [60, 80) x [60, 80) (map 6..8 m), unknown
// column ix < 10 (map x < 1 m). View: centre (5, 5), 0.05 m per pixel, a
// 200 x 200 image, so the grid fills the image and one cell is 2 x 2 pixels:
// map (x, y) -> pixel ((x - 5) / 0.05 + 100, 100 - (y - 5) / 0.05).

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "engine/io/image_io.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/render_to_image.h"
#include "engine/render/renderer.h"
#include "tests/render/render_test_util.h"

namespace locstudio {
namespace {

using testing::IsDark;
using testing::IsLight;
using testing::PixelAt;
using testing::Rgb;

OccupancyGrid StandardGrid() {
  OccupancyGrid grid(100, 100, 0.1, Pose2(0, 0, 0), OccupancyGrid::kFree);
  for (int iy = 60; iy < 80; ++iy) {
    for (int ix = 60; ix < 80; ++ix) grid.Set(ix, iy, OccupancyGrid::kOccupied);
  }
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 10; ++ix) grid.Set(ix, iy, OccupancyGrid::kUnknown);
  }
  return grid;
}

RenderScene BareScene(const OccupancyGrid* grid) {
  RenderScene scene;
  scene.grid = grid;
  scene.view_2d.center = {5.0, 5.0};
  scene.view_2d.m_per_px = 0.05;
  scene.legend = false;
  scene.scale_bar = false;
  scene.north_arrow = false;
  return scene;
}

Image Render(const RenderScene& scene, int w = 200, int h = 200, RendererOptions options = {}) {
  auto image = RenderToImage(scene, w, h, options);
  EXPECT_TRUE(image.ok()) << image.status().ToString();
  return image.ok() ? std::move(image).value() : Image{};
}

void Save(const Image& image, const std::string& name) {
  EXPECT_TRUE(WritePng((testing::RenderOutDir() / name).string(), image).ok());
}

TEST(RendererPixelTest, OccupiedCellsAreDarkFreeLightUnknownGrey) {
  const OccupancyGrid grid = StandardGrid();
  const Image img = Render(BareScene(&grid));
  ASSERT_EQ(img.width, 200);
  Save(img, "pixel_grid.png");
  EXPECT_TRUE(IsDark(PixelAt(img, 140, 60))) << PixelAt(img, 140, 60);   // map (7, 7)
  EXPECT_TRUE(IsDark(PixelAt(img, 121, 79))) << PixelAt(img, 121, 79);   // just inside (6.05, 7.95)
  EXPECT_TRUE(IsLight(PixelAt(img, 118, 60))) << PixelAt(img, 118, 60);  // just left of it, x = 5.9
  EXPECT_TRUE(IsLight(PixelAt(img, 60, 140))) << PixelAt(img, 60, 140);  // map (3, 3)
  const Rgb unknown = PixelAt(img, 10, 100);                             // map (0.5, 5)
  EXPECT_GT(unknown[0], 150);
  EXPECT_LT(unknown[0], 225);
  EXPECT_TRUE(IsLight(PixelAt(img, 21, 100))) << PixelAt(img, 21, 100);  // x = 1.05: free
}

TEST(RendererPixelTest, OutsideTheGridIsBackground) {
  const OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  scene.view_2d.center = {10.0, 5.0};  // the grid ends at x = 10 m, pixel column 100
  scene.background = Rgba::Hex(0x3050a0);
  const Image img = Render(scene);
  EXPECT_EQ(PixelAt(img, 150, 100), (Rgb{0x30, 0x50, 0xa0}));
  EXPECT_TRUE(IsLight(PixelAt(img, 50, 150)));
}

TEST(RendererPixelTest, TrajectoryLineCoversItsPixelsOnly) {
  const OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  scene.trajectories.push_back({"run", {{2.0, 2.0}, {8.0, 2.0}}, Rgba{1.0f, 0.0f, 0.0f, 1.0f}, 4.0f});
  const Image img = Render(scene);
  Save(img, "pixel_trajectory.png");
  // y = 2 -> row 160; x from 2 to 8 -> columns 40 .. 160 (plus 2-pixel caps).
  for (int x : {40, 60, 100, 140, 159}) {
    for (int y : {159, 160}) {
      const Rgb p = PixelAt(img, x, y);
      EXPECT_GT(p[0], 220) << x << "," << y << " " << p;
      EXPECT_LT(p[1], 40) << x << "," << y << " " << p;
      EXPECT_LT(p[2], 40) << x << "," << y << " " << p;
    }
  }
  EXPECT_TRUE(IsLight(PixelAt(img, 100, 152))) << PixelAt(img, 100, 152);  // 8 px above: not the line
  EXPECT_TRUE(IsLight(PixelAt(img, 163, 160))) << PixelAt(img, 163, 160);  // past the end and the cap
  EXPECT_TRUE(IsLight(PixelAt(img, 36, 160))) << PixelAt(img, 36, 160);
}

TEST(RendererPixelTest, CellLayerFillsItsCellsUnderTheTrajectoriesAndShowsItsRamp) {
  const OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  // Bins of 0.5 m from (1, 1): cell (2, 3) spans map [2, 2.5] x [2.5, 3],
  // pixels x 40 .. 50, y 140 .. 150; cell (10, 2) spans [6, 6.5] x [2, 2.5],
  // pixels x 120 .. 130, y 150 .. 160.
  RenderScene::CellLayer layer;
  layer.T_map_cells = Pose2(1.0, 1.0, 0.0);
  layer.cell_m = 0.5;
  layer.cells.push_back({2, 3, Rgba{0.0f, 0.0f, 1.0f, 1.0f}});
  layer.cells.push_back({10, 2, HeatColor(1.0)});
  scene.cell_layers.push_back(layer);
  // A 1 cm cell (a fifth of a pixel) at (8.005, 3.005) drawn 6 px wide: pixels 157 .. 163, 137 .. 143.
  RenderScene::CellLayer tiny;
  tiny.cell_m = 0.01;
  tiny.min_px = 6.0f;
  tiny.cells.push_back({800, 300, Rgba{0.0f, 1.0f, 0.0f, 1.0f}});
  scene.cell_layers.push_back(tiny);
  // A trajectory across cell (2, 3) is drawn over it.
  scene.trajectories.push_back({"run", {{2.25, 2.0}, {2.25, 4.0}}, Rgba{1.0f, 0.0f, 0.0f, 1.0f}, 2.0f});
  const Image img = Render(scene);
  Save(img, "pixel_cell_layer.png");
  for (const auto& [x, y] : {std::pair{41, 141}, {48, 148}, {42, 148}}) {
    const Rgb p = PixelAt(img, x, y);
    EXPECT_LT(p[0], 30) << x << "," << y << " " << p;
    EXPECT_GT(p[2], 220) << x << "," << y << " " << p;
  }
  EXPECT_GT(PixelAt(img, 45, 145)[0], 220) << PixelAt(img, 45, 145);  // the trajectory on top
  EXPECT_LT(PixelAt(img, 45, 145)[2], 40) << PixelAt(img, 45, 145);
  EXPECT_TRUE(IsLight(PixelAt(img, 38, 145))) << PixelAt(img, 38, 145);  // left of the cell
  EXPECT_TRUE(IsLight(PixelAt(img, 48, 152))) << PixelAt(img, 48, 152);  // below it
  for (const auto& [x, y] : {std::pair{158, 138}, {162, 142}, {160, 140}}) {
    EXPECT_GT(PixelAt(img, x, y)[1], 220) << x << "," << y << " " << PixelAt(img, x, y);
    EXPECT_LT(PixelAt(img, x, y)[0], 40) << x << "," << y << " " << PixelAt(img, x, y);
  }
  EXPECT_TRUE(IsLight(PixelAt(img, 165, 140))) << PixelAt(img, 165, 140);
  const Rgb hot = PixelAt(img, 125, 155);  // (6.25, 2.25): the ramp's top
  EXPECT_NEAR(hot[0], 0xbd, 3);
  EXPECT_NEAR(hot[1], 0x00, 3);
  EXPECT_NEAR(hot[2], 0x26, 3);
}

TEST(RendererPixelTest, HeatRampRunsFromPaleYellowToDarkRed) {
  const Rgba lo = HeatColor(0.0), mid = HeatColor(0.5), hi = HeatColor(1.0), above = HeatColor(7.0);
  EXPECT_NEAR(lo.r, 1.0f, 1e-6f);
  EXPECT_NEAR(lo.b, 0xb2 / 255.0f, 1e-6f);
  EXPECT_NEAR(mid.g, 0x8d / 255.0f, 1e-6f);  // the middle stop, fd8d3c
  EXPECT_NEAR(hi.r, 0xbd / 255.0f, 1e-6f);
  EXPECT_NEAR(above.r, hi.r, 1e-6f);
  EXPECT_GT(HeatColor(0.2).g, HeatColor(0.7).g);                             // darker as the error grows
  EXPECT_NEAR(HeatColor(std::nan("")).r, HeatColor(std::nan("")).b, 1e-6f);  // grey for no value
}

TEST(RendererPixelTest, GtMarkerSitsAtItsPixelWithErrorVectorToEstimate) {
  const OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  RenderScene::GtPointLayer gt;
  gt.gt = {3.0, 8.0};        // pixel (60, 40)
  gt.estimate = {4.0, 8.0};  // pixel (80, 40): the error vector runs along row 40
  scene.gt_points.push_back(gt);
  const Image img = Render(scene);
  Save(img, "pixel_gt.png");
  const Rgb centre = PixelAt(img, 60, 40);
  EXPECT_LT(centre[0], 80) << centre;  // the marker's green 0x2ca02c
  EXPECT_GT(centre[1], 130) << centre;
  EXPECT_LT(centre[2], 80) << centre;
  EXPECT_TRUE(IsDark(PixelAt(img, 54, 40))) << PixelAt(img, 54, 40);  // its dark ring at 4.5 .. 6 px
  const Rgb error = PixelAt(img, 72, 40);                             // on the red error vector
  EXPECT_GT(error[0], 180) << error;
  EXPECT_LT(error[1], 90) << error;
  EXPECT_TRUE(IsLight(PixelAt(img, 60, 60))) << PixelAt(img, 60, 60);
}

TEST(RendererPixelTest, TitleTextLeavesInkWhereItIsAndNowhereWithoutIt) {
  const OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  auto count_ink = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < 34; ++y) {
      for (int x = 30; x < 170; ++x) n += IsDark(PixelAt(img, x, y)) ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(count_ink(Render(scene)), 0);
  scene.title = "Pixel test";
  const Image img = Render(scene);
  Save(img, "pixel_title.png");
  EXPECT_GT(count_ink(img), 40);
}

TEST(RendererPixelTest, ThinWallSurvivesZoomingOut) {
  // 400 x 400 cells of 0.1 m, one occupied column at ix = 201, seen at
  // 0.4 m per pixel (4 cells per pixel): the wall falls in pixel column 50.
  OccupancyGrid grid(400, 400, 0.1, Pose2(0, 0, 0), OccupancyGrid::kFree);
  for (int iy = 0; iy < 400; ++iy) grid.Set(201, iy, OccupancyGrid::kOccupied);
  RenderScene scene = BareScene(&grid);
  scene.view_2d.center = {20.0, 20.0};
  scene.view_2d.m_per_px = 0.4;
  const Image img = Render(scene, 100, 100, RendererOptions{0, 4096, ""});
  for (int y : {10, 50, 90}) EXPECT_TRUE(IsDark(PixelAt(img, 50, y))) << y << " " << PixelAt(img, 50, y);
  EXPECT_TRUE(IsLight(PixelAt(img, 45, 50)));
}

TEST(RendererPixelTest, RotatedGridOriginRotatesTheMap) {
  // Origin yaw 90 degrees: cell +x runs along map +y. The occupied square of
  // cells [60, 80) x [60, 80) lands at map x in [-8, -6], y in [6, 8].
  const OccupancyGrid straight = StandardGrid();
  OccupancyGrid grid(100, 100, 0.1, Pose2(0, 0, M_PI / 2), OccupancyGrid::kFree);
  grid.mutable_cells() = straight.cells();
  RenderScene scene = BareScene(&grid);
  scene.view_2d.center = {-5.0, 5.0};
  const Image img = Render(scene);
  EXPECT_TRUE(IsDark(PixelAt(img, 60, 60))) << PixelAt(img, 60, 60);     // map (-7, 7)
  EXPECT_TRUE(IsLight(PixelAt(img, 140, 60))) << PixelAt(img, 140, 60);  // map (-3, 7)
}

TEST(RendererPixelTest, GridUploadsOnlyWhenItChanges) {
  auto ctx = OffscreenContext::Create(64, 64);
  ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
  auto renderer = Renderer::Create(OffscreenContext::GetProcFn());
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  ASSERT_TRUE((*renderer)->Render(scene, 64, 64).ok());
  ASSERT_TRUE((*renderer)->Render(scene, 64, 64).ok());
  EXPECT_EQ((*renderer)->grid_upload_count(), 1);
  scene.grid_version = 1;
  ASSERT_TRUE((*renderer)->Render(scene, 64, 64).ok());
  EXPECT_EQ((*renderer)->grid_upload_count(), 2);
}

TEST(RendererPixelTest, BadSizesAndViewsAreErrorsNotCrashes) {
  const OccupancyGrid grid = StandardGrid();
  RenderScene scene = BareScene(&grid);
  EXPECT_FALSE(RenderToImage(scene, 0, 10).ok());
  EXPECT_FALSE(RenderToImage(scene, 10, 100000).ok());
  scene.view_2d.m_per_px = 0.0;
  EXPECT_FALSE(RenderToImage(scene, 10, 10).ok());
  scene.view_2d.m_per_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(RenderToImage(scene, 10, 10).ok());
}

TEST(RendererPixelTest, MissingFontIsAClearError) {
  RendererOptions options;
  options.font_path = "/nonexistent/font.ttf";
  auto image = RenderToImage(RenderScene{}, 8, 8, options);
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.status().message().find("/nonexistent/font.ttf"), std::string::npos);
}

TEST(RendererPixelTest, LargeMapRendersAcrossTilesUpToTheFarCorner) {
  // 4000 x 4000 cells of 0.05 m (200 m a side), 1024-cell tiles -> 4 x 4
  // tiles. The far (top-right) tile's corner cells are occupied.
  OccupancyGrid grid(4000, 4000, 0.05, Pose2(0, 0, 0), OccupancyGrid::kFree);
  for (int iy = 3960; iy < 4000; ++iy) {
    for (int ix = 3960; ix < 4000; ++ix) grid.Set(ix, iy, OccupancyGrid::kOccupied);
  }
  auto ctx = OffscreenContext::Create(400, 400);
  ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
  auto renderer = Renderer::Create(OffscreenContext::GetProcFn(), RendererOptions{4, 1024, ""});
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  RenderScene scene = BareScene(&grid);
  scene.view_2d.center = {100.0, 100.0};
  scene.view_2d.m_per_px = 0.5;  // the whole map, 10 cells per pixel
  ASSERT_TRUE((*renderer)->Render(scene, 400, 400).ok());
  EXPECT_EQ((*renderer)->grid_tile_count(), 16);
  auto whole = (*ctx)->ReadPixels();
  ASSERT_TRUE(whole.ok());
  Save(*whole, "large_map_whole.png");
  EXPECT_TRUE(IsDark(PixelAt(*whole, 398, 1))) << PixelAt(*whole, 398, 1);
  EXPECT_TRUE(IsLight(PixelAt(*whole, 394, 8))) << PixelAt(*whole, 394, 8);
  EXPECT_TRUE(IsLight(PixelAt(*whole, 1, 398))) << PixelAt(*whole, 1, 398);
  // Zoomed onto the far corner at 1 cell per pixel: the block's edge is at
  // map 198 m, pixel (198 - 195) / 0.05 + 200 = 260 in x and 140 in y.
  scene.view_2d.center = {195.0, 195.0};
  scene.view_2d.m_per_px = 0.05;
  ASSERT_TRUE((*renderer)->Render(scene, 400, 400).ok());
  EXPECT_EQ((*renderer)->grid_upload_count(), 1);
  auto corner = (*ctx)->ReadPixels();
  ASSERT_TRUE(corner.ok());
  EXPECT_TRUE(IsDark(PixelAt(*corner, 262, 138))) << PixelAt(*corner, 262, 138);
  EXPECT_TRUE(IsDark(PixelAt(*corner, 299, 101))) << PixelAt(*corner, 299, 101);  // the very last cell
  EXPECT_TRUE(IsLight(PixelAt(*corner, 258, 142))) << PixelAt(*corner, 258, 142);
  EXPECT_EQ(PixelAt(*corner, 302, 100)[2], 0xef);  // past the grid: background 0xe8ebef
}

TEST(RendererPixelTest, VoxelCubeIsDrawnInTheThreeDView) {
  RenderScene scene;
  scene.view = RenderScene::ViewMode::k3D;
  scene.voxels.push_back({Eigen::Vector3f(0, 0, 0.5f), 1.0f});
  scene.camera_3d.target = {0, 0, 0.5};
  scene.camera_3d.distance_m = 5.0;
  scene.legend = false;
  const Image img = Render(scene, 100, 100);
  const Rgb centre = PixelAt(img, 50, 50);
  EXPECT_NE(centre, (Rgb{0xe8, 0xeb, 0xef})) << centre;
  EXPECT_EQ(PixelAt(img, 2, 2), (Rgb{0xe8, 0xeb, 0xef}));
}

TEST(OffscreenContextTest, ReadsBackTopRowFirstWithAndWithoutAlpha) {
  auto ctx = OffscreenContext::Create(32, 16);
  ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
  EXPECT_NE((*ctx)->Description().find("Core Profile"), std::string::npos) << (*ctx)->Description();
  auto renderer = Renderer::Create(OffscreenContext::GetProcFn(), RendererOptions{0, 4096, ""});
  ASSERT_TRUE(renderer.ok());
  RenderScene scene;
  scene.legend = false;
  scene.scale_bar = false;
  scene.north_arrow = false;
  scene.view_2d.center = {0, 0};
  scene.view_2d.m_per_px = 1.0;
  // A thick blue line across the top rows only (map y = 7 -> row 1).
  scene.trajectories.push_back({"", {{-20, 7}, {20, 7}}, Rgba{0, 0, 1, 1}, 3.0f});
  ASSERT_TRUE((*renderer)->Render(scene, 32, 16).ok());
  auto rgb = (*ctx)->ReadPixels();
  auto rgba = (*ctx)->ReadPixels(true);
  ASSERT_TRUE(rgb.ok() && rgba.ok());
  EXPECT_EQ(rgb->channels, 3);
  EXPECT_EQ(rgba->channels, 4);
  EXPECT_EQ(PixelAt(*rgb, 16, 1), (Rgb{0, 0, 255}));
  EXPECT_EQ(PixelAt(*rgb, 16, 14), (Rgb{0xe8, 0xeb, 0xef}));
  EXPECT_EQ(rgba->data[(1 * 32 + 16) * 4 + 2], 255);
  EXPECT_EQ(rgba->data[(1 * 32 + 16) * 4 + 3], 255);
}

}  // namespace
}  // namespace locstudio
