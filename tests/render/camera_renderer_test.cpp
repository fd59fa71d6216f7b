// The pinhole world renderer: metric depth of known walls (z, not the ray
// length), image orientation, texture richness for ORB, people occlusion,
// the people's shape and gait, and byte-identical repeats.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>

#include "engine/render/camera_renderer.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/world_mesh.h"

namespace locstudio {
namespace {

// Optical frame looking along world +x from (x, y, z): z_c = x_w, x_c = -y_w, y_c = -z_w.
Pose3 LookAlongX(double x, double y, double z) {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Pose3(Eigen::Quaterniond(r), Eigen::Vector3d(x, y, z));
}

double DepthAt(const Image& depth, int u, int v) {
  float d;
  std::memcpy(&d, depth.data.data() + (static_cast<std::size_t>(v) * depth.width + u) * sizeof(float), sizeof(float));
  return static_cast<double>(d);
}

int OrbKeypoints(const Image& rgb) {
  const cv::Mat m(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::Mat gray;
  cv::cvtColor(m, gray, cv::COLOR_RGB2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create()->detect(gray, keypoints);
  return static_cast<int>(keypoints.size());
}

class CameraRendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = OffscreenContext::Create(1, 1);
    ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
    ctx_ = std::move(*ctx);
    ASSERT_TRUE(ctx_->MakeCurrent().ok());
  }
  void TearDown() override { renderer_.reset(); }

  // One wall across the view at x = d, from y = -20 to 20 (and one behind
  // the camera, so the floor and ceiling reach under it).
  void MakeWall(double d, WallLook look, double height = 20.0) {
    WorldMeshOptions options;
    options.wall_height_m = height;
    auto mesh = WorldMesh::FromWalls({{{d, -20.0}, {d, 20.0}, look}, {{-3.0, -20.0}, {-3.0, 20.0}, look}}, options);
    ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
    mesh_ = std::move(*mesh);
    auto r = CameraRenderer::Create(OffscreenContext::GetProcFn(), mesh_, PinholeIntrinsics{});
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    renderer_ = std::move(*r);
  }

  std::unique_ptr<OffscreenContext> ctx_;
  WorldMesh mesh_;
  std::unique_ptr<CameraRenderer> renderer_;
};

TEST_F(CameraRendererTest, DepthOfAWallIsItsDistanceAlongTheOpticalAxisAtEveryPixel) {
  for (const double d : {0.6, 1.5, 3.0, 4.5, 8.0}) {
    MakeWall(d, d < 2.0 ? WallLook::kTextured : WallLook::kPlain);  // 20 m textured walls are slow to paint
    Image rgb, depth;
    ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 10.0), {}, &rgb, &depth).ok());
    ASSERT_EQ(depth.width, 640);
    ASSERT_EQ(depth.height, 480);
    for (const auto& [u, v] : std::vector<std::pair<int, int>>{{320, 240}, {0, 0}, {639, 479}, {50, 400}, {600, 30}}) {
      EXPECT_NEAR(DepthAt(depth, u, v), d, 1e-3) << "d " << d << " pixel " << u << "," << v;
    }
    // The corner pixel's ray is much longer than z: the image holds z.
    const double ray = d * std::hypot(1.0, 319.5 / 525.0, 239.5 / 525.0);
    EXPECT_GT(ray - DepthAt(depth, 0, 0), 0.1 * d);
  }
}

TEST_F(CameraRendererTest, FloorIsAtTheBottomOfTheImageAndTheCeilingAtTheTop) {
  MakeWall(30.0, WallLook::kPlain, 2.5);
  Image rgb, depth;
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.2), {}, &rgb, &depth).ok());
  // Row v sees the floor (1.2 m below) at z = 1.2 fy / (v - cy).
  EXPECT_NEAR(DepthAt(depth, 320, 470), 1.2 * 525.0 / (470 - 239.5), 1e-3);
  EXPECT_NEAR(DepthAt(depth, 100, 460), 1.2 * 525.0 / (460 - 239.5), 1e-3);
  // Row 10 sees the ceiling, 1.3 m above.
  EXPECT_NEAR(DepthAt(depth, 320, 10), 1.3 * 525.0 / (239.5 - 10), 1e-3);
  const auto lum = [&](int u, int v) {
    const std::uint8_t* p = rgb.data.data() + (static_cast<std::size_t>(v) * 640 + u) * 3;
    return p[0] + p[1] + p[2];
  };
  EXPECT_LT(lum(320, 470), lum(320, 10));  // dark floor below, light ceiling above
}

TEST_F(CameraRendererTest, TexturedWallGivesManyOrbKeypointsAndPlainWallAlmostNone) {
  MakeWall(2.0, WallLook::kTextured, 2.5);
  Image rgb;
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.2), {}, &rgb, nullptr).ok());
  const int textured = OrbKeypoints(rgb);
  EXPECT_GE(textured, 300);
  MakeWall(2.0, WallLook::kPlain, 2.5);
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.2), {}, &rgb, nullptr).ok());
  const int plain = OrbKeypoints(rgb);
  EXPECT_LT(plain, 30);
  std::printf("ORB keypoints: textured %d, plain %d\n", textured, plain);
}

TEST_F(CameraRendererTest, PersonInFrontOfTheWallOccludesIt) {
  MakeWall(5.0, WallLook::kPlain);
  Image rgb, depth;
  const CameraPerson person{{3.0, 0.0}, 0.3, 1.7, 1};
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.2), {person}, &rgb, &depth).ok());
  // The torso's near side: inside the 0.3 m footprint, nearer than its centre.
  EXPECT_GT(DepthAt(depth, 320, 240), 2.7);
  EXPECT_LT(DepthAt(depth, 320, 240), 2.95);
  EXPECT_NEAR(DepthAt(depth, 20, 240), 5.0, 1e-3);     // beside the person: the wall
  const CameraPerson behind{{6.0, 0.0}, 0.3, 1.7, 1};  // behind the wall: hidden
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.2), {behind}, &rgb, &depth).ok());
  EXPECT_NEAR(DepthAt(depth, 320, 240), 5.0, 1e-3);
}

// Pixels of a row on a person 3 m away (nearer than the floor at 3.7 m on
// low rows and the wall at 5 m).
int BodyWidth(const Image& depth, int v) {
  int n = 0;
  for (int u = 0; u < depth.width; ++u) n += DepthAt(depth, u, v) < 3.4 ? 1 : 0;
  return n;
}

TEST_F(CameraRendererTest, PersonHasAHeadNarrowerThanTheShouldersAndLegsThatSwingApart) {
  MakeWall(5.0, WallLook::kPlain);
  Image rgb, depth;
  // Facing the camera, camera 1 m high, 3 m away: the head's centre (1.59 m)
  // on row 136, the shoulders (1.35 m) on row 178.
  CameraPerson person{{3.0, 0.0}, 0.25, 1.7, 2};
  person.heading_rad = M_PI;
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.0), {person}, &rgb, &depth).ok());
  const int head = BodyWidth(depth, 136), shoulders = BodyWidth(depth, 178);
  EXPECT_GT(head, 25);  // 0.17 m wide: 30 px
  EXPECT_LT(head, 0.7 * shoulders) << head << " vs " << shoulders;
  EXPECT_LT(shoulders, 2 * 0.25 * 525.0 / 3.0 + 4) << "the body fits in its footprint";
  // Walking across the view (facing +y): legs together at phase 0, apart a
  // quarter cycle later. Row 380 crosses the person's plane 0.2 m above the
  // floor, between the feet, and meets the floor 3.74 m away.
  person.heading_rad = M_PI / 2;
  person.walk_phase_rad = 0.0;
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.0), {person}, &rgb, &depth).ok());
  EXPECT_LT(DepthAt(depth, 320, 380), 3.2) << "legs together: a leg in the middle";
  person.walk_phase_rad = M_PI / 2;
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.0, 1.0), {person}, &rgb, &depth).ok());
  EXPECT_NEAR(DepthAt(depth, 320, 380), 3.74, 0.02) << "legs apart: the floor between them";
  EXPECT_GT(BodyWidth(depth, 380), 20) << "the two legs";
}

TEST_F(CameraRendererTest, SameInputsGiveTheSameBytes) {
  MakeWall(3.0, WallLook::kTextured, 2.5);
  Image a, b, da, db;
  const std::vector<CameraPerson> people{{{2.0, 0.4}, 0.25, 1.7, 3}};
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.1, 1.0), people, &a, &da).ok());
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.5, 0.0, 1.0), {}, &b, &db).ok());
  EXPECT_NE(a.data, b.data);
  ASSERT_TRUE(renderer_->Render(LookAlongX(0.0, 0.1, 1.0), people, &b, &db).ok());
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(da.data, db.data);
}

TEST(WorldMeshTest, CollinearPiecesMergeAndGridBoundariesBecomeLongRuns) {
  const auto merged = MergeCollinearWalls({{{0, 0}, {1, 0}, WallLook::kTextured},
                                           {{1, 0}, {3, 0}, WallLook::kTextured},
                                           {{3, 0}, {3, 2}, WallLook::kTextured},
                                           {{3, 2}, {3, 4}, WallLook::kPlain}});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].b, Eigen::Vector2d(3, 0));
  // A 20 x 1 block of occupied cells: 4 boundary runs, not 42 cell edges.
  OccupancyGrid grid(30, 10, 0.1, Pose2(-1.0, -1.0, 0.0), 0);
  for (int x = 5; x < 25; ++x) grid.Set(x, 4, 100);
  const auto runs = GridWallSegments(grid, WallLook::kPlain);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_NEAR((runs[0].b - runs[0].a).norm(), 2.0, 1e-9);
  auto mesh = WorldMesh::FromGrid(grid, WallLook::kTextured, WorldMeshOptions{});
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->quad_count(), 4 + 2);  // walls + floor + ceiling
}

}  // namespace
}  // namespace locstudio
