// Golden images: whole scenes rendered at 320 x 240 and compared with PNGs
// under tests/render/golden/ (a pixel differs when a channel is off by more
// than kTolerance; at most kMaxDiffering of them may). Regenerate with
//   LOCSTUDIO_UPDATE_GOLDEN=1 build/tests/test_render --gtest_filter='RendererGolden*'
// and look at the new PNGs before committing them. On a mismatch the
// rendered image and a difference mask are left in the render output folder.

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/image_io.h"
#include "engine/render/render_to_image.h"
#include "tests/render/demo_scenes.h"
#include "tests/render/render_test_util.h"

namespace locstudio {
namespace {

constexpr int kW = 320;
constexpr int kH = 240;
constexpr int kTolerance = 48;
constexpr double kMaxDiffering = 0.01;

bool UpdateGolden() {
  const char* env = std::getenv("LOCSTUDIO_UPDATE_GOLDEN");
  return env != nullptr && std::string(env) == "1";
}

void CompareWithGolden(const Image& actual, const std::string& name) {
  const std::string golden_path = std::string(LOCSTUDIO_RENDER_GOLDEN_DIR) + "/" + name + ".png";
  const std::string out = (testing::RenderOutDir() / (name + ".png")).string();
  ASSERT_TRUE(WritePng(out, actual).ok());
  if (UpdateGolden()) {
    ASSERT_TRUE(WritePng(golden_path, actual).ok());
    GTEST_SKIP() << "golden image rewritten: " << golden_path;
  }
  auto golden = ReadImage(golden_path);
  ASSERT_TRUE(golden.ok()) << golden.status().ToString() << " (LOCSTUDIO_UPDATE_GOLDEN=1 writes it)";
  ASSERT_EQ(golden->width, actual.width);
  ASSERT_EQ(golden->height, actual.height);
  ASSERT_EQ(golden->channels, 3);
  Image diff;
  diff.width = actual.width;
  diff.height = actual.height;
  diff.channels = 1;
  diff.data.assign(static_cast<std::size_t>(actual.width * actual.height), 0);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < diff.data.size(); ++i) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(int{actual.data[3 * i + c]} - int{golden->data[3 * i + c]}));
    }
    if (worst > kTolerance) {
      ++differing;
      diff.data[i] = 255;
    }
  }
  const double fraction = static_cast<double>(differing) / static_cast<double>(diff.data.size());
  if (fraction > kMaxDiffering) {
    const std::string diff_path = (testing::RenderOutDir() / (name + "_diff.png")).string();
    EXPECT_TRUE(WritePng(diff_path, diff).ok());
    ADD_FAILURE() << name << ": " << differing << " pixels (" << 100.0 * fraction << " %) differ from " << golden_path
                  << "; rendered: " << out << ", mask: " << diff_path;
  }
}

TEST(RendererGoldenTest, GridTrajectoriesGtPointsAndOverlays2D) {
  const OccupancyGrid grid = testing::DemoRoomGrid();
  RenderScene scene = testing::DemoScene2D(&grid);
  scene.view_2d = FitView2D(scene, kW, kH);
  auto image = RenderToImage(scene, kW, kH);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  CompareWithGolden(*image, "scene_2d");
}

TEST(RendererGoldenTest, VoxelsOverTheGroundGrid3D) {
  const OccupancyGrid grid = testing::DemoRoomGrid();
  RenderScene scene = testing::DemoScene3D(&grid);
  scene.fit_view = true;
  auto image = RenderToImage(scene, kW, kH);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  CompareWithGolden(*image, "voxels_3d");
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
