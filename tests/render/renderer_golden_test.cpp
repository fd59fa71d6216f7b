// Golden images: whole scenes rendered at 320 x 240 and compared with PNGs
// under tests/render/golden/ tile by tile (tests/render/golden_compare.h:
// a 16 x 16 tile fails when more than 3 of its pixels are off by more than
// 32/255, or its mean difference is above 4). Regenerate with
//   LOCSTUDIO_UPDATE_GOLDEN=1 build/tests/test_render --gtest_filter='RendererGolden*'
// and look at the new PNGs before committing them. On a mismatch the
// rendered image and a difference mask (failing tiles grey, differing
// pixels white) are left in the render output folder.

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/image_io.h"
#include "engine/render/render_to_image.h"
#include "tests/render/demo_scenes.h"
#include "tests/render/golden_compare.h"
#include "tests/render/render_test_util.h"

namespace locstudio {
namespace {

constexpr int kW = 320;
constexpr int kH = 240;

bool UpdateGolden() {
  const char* env = std::getenv("LOCSTUDIO_UPDATE_GOLDEN");
  return env != nullptr && std::string(env) == "1";
}

std::string GoldenPath(const std::string& name) {
  return std::string(LOCSTUDIO_RENDER_GOLDEN_DIR) + "/" + name + ".png";
}

// The tile comparison of `actual` with golden/<name>.png; the rendered
// image is written as <out>/<label>.png and, on a mismatch, the mask as
// <out>/<label>_diff.png.
testing::GoldenDiff DiffWithGolden(const Image& actual, const std::string& name, const std::string& label) {
  const std::string out = (testing::RenderOutDir() / (label + ".png")).string();
  EXPECT_TRUE(WritePng(out, actual).ok());
  auto golden = ReadImage(GoldenPath(name));
  if (!golden.ok() || golden->width != actual.width || golden->height != actual.height || golden->channels != 3) {
    ADD_FAILURE() << GoldenPath(name) << ": missing or not a " << actual.width << "x" << actual.height
                  << " RGB image (LOCSTUDIO_UPDATE_GOLDEN=1 writes it)";
    return {};
  }
  testing::GoldenDiff diff = testing::CompareTiles(actual, *golden);
  if (!diff.matches()) {
    EXPECT_TRUE(WritePng((testing::RenderOutDir() / (label + "_diff.png")).string(), diff.mask).ok());
  }
  return diff;
}

void CompareWithGolden(const Image& actual, const std::string& name) {
  if (UpdateGolden()) {
    ASSERT_TRUE(WritePng(GoldenPath(name), actual).ok());
    GTEST_SKIP() << "golden image rewritten: " << GoldenPath(name);
  }
  const testing::GoldenDiff diff = DiffWithGolden(actual, name, name);
  EXPECT_TRUE(diff.matches()) << name << ": " << diff.Describe() << " from " << GoldenPath(name)
                              << "; rendered and mask in " << testing::RenderOutDir();
}

// The whole-image rule the tiles replaced: at most 1 % of the pixels off by
// more than 48/255.
bool PassesWholeImageBudget(const Image& actual, const std::string& name) {
  auto golden = ReadImage(GoldenPath(name));
  if (!golden.ok()) return false;
  const testing::GoldenDiff loose = testing::CompareTiles(
      actual, *golden,
      {.tile_px = 1 << 20, .tolerance = 48, .max_differing_per_tile = kW * kH / 100, .max_tile_mean = 255.0});
  return loose.matches();
}

Image RenderDemo2D(RenderScene scene) {
  scene.view_2d = FitView2D(scene, kW, kH);
  auto image = RenderToImage(scene, kW, kH);
  EXPECT_TRUE(image.ok()) << image.status().ToString();
  return image.ok() ? *image : Image{};
}

TEST(RendererGoldenTest, GridTrajectoriesGtPointsAndOverlays2D) {
  const OccupancyGrid grid = testing::DemoRoomGrid();
  const Image image = RenderDemo2D(testing::DemoScene2D(&grid));
  ASSERT_FALSE(image.data.empty());
  CompareWithGolden(image, "scene_2d");
}

TEST(RendererGoldenTest, VoxelsOverTheGroundGrid3D) {
  const OccupancyGrid grid = testing::DemoRoomGrid();
  RenderScene scene = testing::DemoScene3D(&grid);
  scene.fit_view = true;
  auto image = RenderToImage(scene, kW, kH);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  CompareWithGolden(*image, "voxels_3d");
}

// The comparison can fail: the same scene without its legend, or without
// one ground-truth point (marker, label and error line), does not match
// the golden image.
TEST(RendererGoldenTest, ARenderWithoutItsLegendFailsTheComparison) {
  const OccupancyGrid grid = testing::DemoRoomGrid();
  RenderScene scene = testing::DemoScene2D(&grid);
  scene.legend = false;
  const Image image = RenderDemo2D(scene);
  ASSERT_FALSE(image.data.empty());
  const testing::GoldenDiff diff = DiffWithGolden(image, "scene_2d", "scene_2d_no_legend");
  EXPECT_FALSE(diff.matches());
  EXPECT_GE(diff.failing_tiles, 20) << diff.Describe();
}

TEST(RendererGoldenTest, ARenderWithoutAGtPointMarkerFailsTheComparison) {
  const OccupancyGrid grid = testing::DemoRoomGrid();
  RenderScene scene = testing::DemoScene2D(&grid);
  ASSERT_FALSE(scene.gt_points.empty());
  scene.gt_points.erase(scene.gt_points.begin() + 3);  // P4, bottom middle
  const Image image = RenderDemo2D(scene);
  ASSERT_FALSE(image.data.empty());
  const testing::GoldenDiff diff = DiffWithGolden(image, "scene_2d", "scene_2d_no_p4");
  EXPECT_FALSE(diff.matches()) << diff.Describe();
  // The whole-image budget the tiles replaced would have let it pass.
  EXPECT_TRUE(PassesWholeImageBudget(image, "scene_2d")) << diff.Describe();
}

TEST(RendererGoldenTest, LargeReportImageLooksRight) {
  // Not compared: a 1024 x 768 render of the 2-D scene for a human to look at.
  const OccupancyGrid grid = testing::DemoRoomGrid();
  RenderScene scene = testing::DemoScene2D(&grid);
  scene.fit_view = true;
  auto image = RenderToImage(scene, 1024, 768);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_TRUE(WritePng((testing::RenderOutDir() / "scene_2d_1024.png").string(), *image).ok());
  RenderScene s3 = testing::DemoScene3D(&grid);
  s3.fit_view = true;
  auto image3 = RenderToImage(s3, 1024, 768);
  ASSERT_TRUE(image3.ok()) << image3.status().ToString();
  EXPECT_TRUE(WritePng((testing::RenderOutDir() / "voxels_3d_1024.png").string(), *image3).ok());
}

}  // namespace
}  // namespace locstudio
