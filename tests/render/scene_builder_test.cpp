#include "engine/render/scene_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/render/text.h"

namespace locstudio {
namespace {

TEST(SceneBuilderTest, NiceLengthIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceLength(7.3), 5.0);
  EXPECT_DOUBLE_EQ(NiceLength(4.99), 2.0);
  EXPECT_DOUBLE_EQ(NiceLength(1.5), 1.0);
  EXPECT_DOUBLE_EQ(NiceLength(0.031), 0.02);
  EXPECT_DOUBLE_EQ(NiceLength(2000.0), 2000.0);
  EXPECT_DOUBLE_EQ(NiceLength(0.0), 1.0);
}

TEST(SceneBuilderTest, FormatLengthPicksAUnit) {
  EXPECT_EQ(FormatLength(20.0), "20 m");
  EXPECT_EQ(FormatLength(0.5), "50 cm");
  EXPECT_EQ(FormatLength(2000.0), "2 km");
  EXPECT_EQ(FormatLength(0.005), "5 mm");
}

TEST(SceneBuilderTest, PolylineMakesSixVerticesPerFiniteSegment) {
  DrawList list;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  list.Polyline({{0, 0}, {1, 0}, {nan, 0}, {2, 0}, {3, 0}}, 0.0, 2.0f, Rgba{});
  EXPECT_EQ(list.lines.size(), 12u);  // segments 0-1 and 2-3; the NaN breaks the line
  EXPECT_FLOAT_EQ(list.lines[0].width_px, 2.0f);
}

TEST(SceneBuilderTest, PolylineDropsPointsCloserThanMinStepButKeepsTheLast) {
  DrawList list;
  list.Polyline({{0, 0}, {0.1, 0}, {0.2, 0}, {1.0, 0}, {1.1, 0}}, 0.0, 1.0f, Rgba{}, 0.5);
  ASSERT_EQ(list.lines.size(), 12u);  // 0 -> 1.0 and 1.0 -> 1.1 (the last point)
  EXPECT_FLOAT_EQ(list.lines[0].bx, 1.0f);
  EXPECT_FLOAT_EQ(list.lines[6].bx, 1.1f);
}

TEST(SceneBuilderTest, WorldLayersScaleMarkersByMetresPerPixel) {
  RenderScene scene;
  RenderScene::GtPointLayer gt;
  gt.gt = {1.0, 2.0};
  scene.gt_points.push_back(gt);
  DrawList list;
  BuildWorldLayers(scene, 0.1, 0.0, &list);
  ASSERT_FALSE(list.tris.empty());
  double max_r = 0.0;
  for (const TriVertex& v : list.tris)
    max_r = std::max(max_r, std::hypot(static_cast<double>(v.x) - 1.0, static_cast<double>(v.y) - 2.0));
  EXPECT_NEAR(max_r, 0.6, 1e-5);  // the 6-pixel outer ring at 0.1 m per pixel
}

TEST(SceneBuilderTest, OverlayHasLegendRowsForEachLayerKind) {
  RenderScene scene;
  scene.trajectories.push_back({"mcl", {}, Rgba{}, 2.0f});
  scene.trajectories.push_back({"amcl", {}, Rgba{}, 2.0f});
  RenderScene::GtPointLayer gt;
  gt.label = "P1";
  gt.estimate = Eigen::Vector2d(1.0, 0.0);
  scene.gt_points.push_back(gt);
  scene.title = "T";
  OverlayView v;
  v.view_projection = View2D{}.ViewProjection(200, 200);
  v.width_px = 200;
  v.height_px = 200;
  v.m_per_px = 0.05;
  DrawList list;  // scale bar: at most 200 / 4 = 50 px = 2.5 m -> 2 m
  BuildOverlay(
      scene, v,
      [](const std::string& s, float px) {
        return TextExtent{static_cast<float>(s.size()) * px * 0.5f, px * 0.8f, px * 0.2f};
      },
      &list);
  std::vector<std::string> texts;
  for (const auto& t : list.texts) texts.push_back(t.text);
  EXPECT_THAT(texts, ::testing::UnorderedElementsAre("P1", "T", "mcl", "amcl", "ground-truth point",
                                                     "error to estimate", "2 m", "N"));
}

// A scene whose data fills the top-right and bottom-left quarters of a
// 400 x 300 image (0.05 m per pixel, centred on the origin): the corners
// the legend and the scale bar used to take.
struct CrowdedCorners {
  RenderScene scene;
  OverlayView view;
  Eigen::AlignedBox2d data_px[2];  // the two zig-zags' pixel bounds
};

CrowdedCorners MakeCrowdedCorners() {
  CrowdedCorners c;
  c.view.width_px = 400;
  c.view.height_px = 300;
  c.view.m_per_px = 0.05;
  View2D view;
  view.m_per_px = 0.05;
  c.view.view_projection = view.ViewProjection(400, 300);
  const auto to_px = [](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(200.0 + p.x() / 0.05, 150.0 - p.y() / 0.05);
  };
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? 1.0 : -1.0;  // top-right, then bottom-left
    RenderScene::TrajectoryLayer t{k == 0 ? "mcl" : "amcl", {}, Rgba{}, 2.0f};
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Vector2d p = sign * Eigen::Vector2d(1.0 + 8.5 * i / 20.0, i % 2 == 0 ? 1.0 : 7.2);
      t.points.push_back(p);
      c.data_px[k].extend(to_px(p));
    }
    c.scene.trajectories.push_back(t);
  }
  RenderScene::GtPointLayer p1;
  p1.label = "P1";
  p1.gt = {8.0, 6.0};
  p1.estimate = Eigen::Vector2d(8.3, 5.8);
  c.scene.gt_points.push_back(p1);
  return c;
}

TextExtent FixedWidthText(const std::string& s, float px) {
  return {static_cast<float>(s.size()) * px * 0.5f, px * 0.8f, px * 0.2f};
}

bool Intersects(const Eigen::AlignedBox2d& a, const Eigen::AlignedBox2d& b) {
  return !a.isEmpty() && !b.isEmpty() && a.intersects(b);
}

TEST(SceneBuilderTest, LegendAndScaleBarLeaveTheCornersTheDataFills) {
  const CrowdedCorners c = MakeCrowdedCorners();
  DrawList list;
  const OverlayLayout layout = BuildOverlay(c.scene, c.view, FixedWidthText, &list);
  ASSERT_FALSE(layout.legend.isEmpty());
  ASSERT_FALSE(layout.scale_bar.isEmpty());
  ASSERT_EQ(layout.gt_labels.size(), 1u);
  for (const Eigen::AlignedBox2d& data : c.data_px) {
    EXPECT_FALSE(Intersects(layout.legend, data)) << "legend over a trajectory";
    EXPECT_FALSE(Intersects(layout.scale_bar, data)) << "scale bar over a trajectory";
    EXPECT_FALSE(Intersects(layout.north_arrow, data)) << "north arrow over a trajectory";
  }
  EXPECT_FALSE(Intersects(layout.legend, layout.gt_labels[0])) << "P1's label hidden";
  EXPECT_FALSE(Intersects(layout.legend, layout.scale_bar));
  EXPECT_FALSE(Intersects(layout.legend, layout.north_arrow));
  EXPECT_FALSE(Intersects(layout.scale_bar, layout.north_arrow));
  // The texts are drawn where the boxes are: the legend's rows and the scale bar's label.
  for (const auto& t : list.texts) {
    if (t.text == "mcl" || t.text == "ground-truth point") {
      EXPECT_TRUE(layout.legend.contains(t.top_left.cast<double>())) << t.text;
    }
    if (t.text == "2 m") {
      EXPECT_TRUE(layout.scale_bar.contains(t.top_left.cast<double>()));
    }
  }
  for (const Eigen::AlignedBox2d& box : {layout.legend, layout.scale_bar, layout.north_arrow}) {
    EXPECT_GE(box.min().x(), 0.0);
    EXPECT_GE(box.min().y(), 0.0);
    EXPECT_LE(box.max().x(), 400.0);
    EXPECT_LE(box.max().y(), 300.0);
  }
}

TEST(SceneBuilderTest, LegendKeepsTheTopRightCornerWhileItIsFree) {
  CrowdedCorners c = MakeCrowdedCorners();
  c.scene.trajectories.erase(c.scene.trajectories.begin());  // only the bottom-left zig-zag
  c.scene.gt_points.clear();
  DrawList list;
  const OverlayLayout layout = BuildOverlay(c.scene, c.view, FixedWidthText, &list);
  EXPECT_NEAR(layout.legend.max().x(), 390.0, 1e-9);
  EXPECT_NEAR(layout.legend.min().y(), 10.0, 1e-9);
  EXPECT_NEAR(layout.north_arrow.max().x(), 390.0, 1e-9);  // bottom-right, as before
  EXPECT_GT(layout.north_arrow.min().y(), 150.0);
}

TEST(TextTest, DecodeUtf8HandlesMultibyteAndInvalidBytes) {
  EXPECT_EQ(DecodeUtf8("a\xce\xb8"), (std::vector<char32_t>{U'a', 0x3B8}));
  EXPECT_EQ(DecodeUtf8("\xe2\x86\x92"), (std::vector<char32_t>{0x2192}));
  EXPECT_EQ(DecodeUtf8("\xff"
                       "b"),
            (std::vector<char32_t>{0xFFFD, U'b'}));
  EXPECT_EQ(DecodeUtf8("\xce"), (std::vector<char32_t>{0xFFFD}));  // truncated
}

TEST(TextTest, MeasureGrowsWithLengthAndSizeWithoutAContext) {
  auto text = TextRenderer::Create(nullptr, "");
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  const TextExtent a = (*text)->Measure("ab", 13.0f);
  const TextExtent b = (*text)->Measure("abab", 13.0f);
  const TextExtent c = (*text)->Measure("ab", 26.0f);
  EXPECT_GT(a.width, 8.0f);
  EXPECT_NEAR(b.width, 2.0f * a.width, 0.01f);
  EXPECT_GT(c.width, 1.8f * a.width);
  EXPECT_GT(a.ascent, 9.0f);
  EXPECT_GT(a.descent, 1.0f);
}

}  // namespace
}  // namespace locstudio
