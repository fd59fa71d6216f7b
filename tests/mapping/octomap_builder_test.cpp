// The OctoMap builder on synthetic depth images: points land where the
// depth says, rays clear free space (also where an earlier image saw a
// surface), far readings only clear, the keyframe path gives the same tree,
// and errors name what is wrong.

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "engine/core/config_io.h"
#include "engine/mapping/octomap_builder.h"
#include "maps/image_codec.h"
#include "maps/octomap_voxels.h"

namespace locstudio {
namespace {

CameraInfo SmallCamera() {
  CameraInfo c;
  c.width = 80;
  c.height = 60;
  c.fx = c.fy = 60.0;
  c.cx = 39.5;
  c.cy = 29.5;
  c.depth_scale = 5000.0;
  return c;
}

// Every pixel at depth z (metres) along the optical axis: a plane facing the camera.
Image FlatDepth(const CameraInfo& c, double z) {
  Image im;
  im.width = c.width;
  im.height = c.height;
  im.channels = 1;
  im.type = PixelType::kU16;
  im.data.resize(static_cast<std::size_t>(c.width) * c.height * 2);
  const auto raw = static_cast<std::uint16_t>(std::lround(z * c.depth_scale));
  for (std::size_t i = 0; i < im.data.size(); i += 2) std::memcpy(&im.data[i], &raw, 2);
  return im;
}

// The camera at (0, 0, 1) looking along +x of the map (optical z = map x, optical x = map -y, optical y = map -z).
Pose3 LookingAlongX() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Pose3(Eigen::Quaterniond(R), Eigen::Vector3d(0, 0, 1));
}

std::unique_ptr<octomap::OcTree> ReadTree(const std::string& bt) {
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  std::istringstream in(bt);
  tree->readBinary(in);
  return tree;
}

bool Occupied(const octomap::OcTree& tree, double x, double y, double z) {
  const octomap::OcTreeNode* n = tree.search(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return n != nullptr && tree.isNodeOccupied(n);
}

bool Free(const octomap::OcTree& tree, double x, double y, double z) {
  const octomap::OcTreeNode* n = tree.search(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return n != nullptr && !tree.isNodeOccupied(n);
}

OctomapConfig Config() {
  OctomapConfig c;
  c.pixel_stride = 1;
  return c;
}

TEST(OctomapBuilderTest, AWallInFrontIsOccupiedAndTheSpaceBeforeItFree) {
  const CameraInfo cam = SmallCamera();
  auto b = OctomapBuilder::Create(Config());
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  ASSERT_TRUE(b->Insert(FlatDepth(cam, 2.0), cam, LookingAlongX()).ok());
  auto r = b->Finish();
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->images, 1u);
  EXPECT_EQ(r->points, 80u * 60u);
  EXPECT_LT(r->points_inserted, r->points);  // the voxel filter thinned the cloud
  EXPECT_GT(r->points_inserted, 100u);
  auto voxels = ReadOctomapVoxels(r->bt);
  ASSERT_TRUE(voxels.ok()) << voxels.status().ToString();
  ASSERT_GT(voxels->occupied.size(), 100u);
  EXPECT_EQ(voxels->occupied.size(), r->occupied_leaves);
  for (const OctomapVoxel& v : voxels->occupied) {
    EXPECT_NEAR(v.center.x(), 2.0, 0.05) << v.center.transpose();  // x in [2.0, 2.05): the cell holding x = 2
    EXPECT_LE(std::abs(v.center.y()), 2.0 * 40.0 / 60.0 + 0.05);   // inside the field of view
  }
  const auto tree = ReadTree(r->bt);
  EXPECT_TRUE(Occupied(*tree, 2.01, 0.0, 1.0));
  EXPECT_TRUE(Free(*tree, 1.0, 0.0, 1.0));
  EXPECT_TRUE(Free(*tree, 0.3, 0.0, 1.0));
  EXPECT_EQ(tree->search(-1.0f, 0.0f, 1.0f), nullptr);  // behind the camera: unknown
  EXPECT_EQ(tree->search(3.0f, 0.0f, 1.0f), nullptr);   // behind the wall: unknown
}

TEST(OctomapBuilderTest, LaterImagesClearWhatIsNoLongerThere) {
  const CameraInfo cam = SmallCamera();
  auto b = OctomapBuilder::Create(Config());
  ASSERT_TRUE(b.ok());
  ASSERT_TRUE(b->Insert(FlatDepth(cam, 2.0), cam, LookingAlongX()).ok());
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(b->Insert(FlatDepth(cam, 3.0), cam, LookingAlongX()).ok());
  auto r = b->Finish();
  ASSERT_TRUE(r.ok());
  const auto tree = ReadTree(r->bt);
  EXPECT_TRUE(Free(*tree, 2.01, 0.0, 1.0));  // the wall that moved away
  EXPECT_TRUE(Occupied(*tree, 3.01, 0.0, 1.0));
}

TEST(OctomapBuilderTest, ReadingsBeyondMaxRangeOnlyClear) {
  const CameraInfo cam = SmallCamera();
  OctomapConfig c = Config();
  c.max_range_m = 3.0;
  auto b = OctomapBuilder::Create(c);
  ASSERT_TRUE(b.ok());
  ASSERT_TRUE(b->Insert(FlatDepth(cam, 5.0), cam, LookingAlongX()).ok());
  auto r = b->Finish();
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->occupied_leaves, 0u);
  EXPECT_GT(r->free_leaves, 0u);
  const auto tree = ReadTree(r->bt);
  EXPECT_TRUE(Free(*tree, 2.5, 0.0, 1.0));
  EXPECT_EQ(tree->search(4.0f, 0.0f, 1.0f), nullptr);
}

TEST(OctomapBuilderTest, ResolutionIsAParameter) {
  const CameraInfo cam = SmallCamera();
  OctomapConfig c = Config();
  std::vector<ConfigView> views = {Bind("octomap", c)};
  ASSERT_TRUE(ApplyOverride("octomap.resolution=0.2", views).ok());
  ASSERT_TRUE(ApplyOverride("octomap.filter_leaf=0.2", views).ok());
  EXPECT_DOUBLE_EQ(c.resolution_m, 0.2);
  auto b = OctomapBuilder::Create(c);
  ASSERT_TRUE(b.ok());
  ASSERT_TRUE(b->Insert(FlatDepth(cam, 2.0), cam, LookingAlongX()).ok());
  auto r = b->Finish();
  ASSERT_TRUE(r.ok());
  auto voxels = ReadOctomapVoxels(r->bt);
  ASSERT_TRUE(voxels.ok());
  EXPECT_DOUBLE_EQ(voxels->resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(r->resolution_m, 0.2);
  for (const OctomapVoxel& v : voxels->occupied) EXPECT_GE(v.size_m, 0.2 - 1e-9);
}

TEST(OctomapBuilderTest, KeyframesGiveTheSameTreeAsTheirImages) {
  const CameraInfo cam = SmallCamera();
  std::vector<Keyframe> keyframes(2);
  const Pose3 T_base_camera = LookingAlongX();
  for (int i = 0; i < 2; ++i) {
    Keyframe& k = keyframes[i];
    k.id = i;
    k.camera = cam;
    k.T_base_camera = T_base_camera;
    k.T_map_base = Pose3::FromPose2(Pose2(0.5 * i, 0.2, 0.3 * i));
    auto png = EncodePng(FlatDepth(cam, 1.5 + i));
    ASSERT_TRUE(png.ok());
    k.depth_png = *png;
  }
  std::vector<double> progress;
  auto from_keyframes = BuildOctomap(keyframes, Config(), [&](double f, std::string_view) { progress.push_back(f); });
  ASSERT_TRUE(from_keyframes.ok()) << from_keyframes.status().ToString();
  auto b = OctomapBuilder::Create(Config());
  ASSERT_TRUE(b.ok());
  for (const Keyframe& k : keyframes) ASSERT_TRUE(b->Insert(FlatDepth(cam, 1.5 + k.id), cam, k.T_map_camera()).ok());
  auto direct = b->Finish();
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(from_keyframes->bt, direct->bt);
  EXPECT_EQ(from_keyframes->images, 2u);
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
  // Cancelled before the first keyframe.
  CancelToken cancel;
  cancel.Cancel();
  auto cancelled = BuildOctomap(keyframes, Config(), {}, &cancel);
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.status().code(), StatusCode::kCancelled);
  // A depth PNG that does not decode names the keyframe.
  keyframes[1].depth_png = "not a png";
  auto bad = BuildOctomap(keyframes, Config());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("keyframe 1"), std::string::npos) << bad.status().ToString();
}

TEST(OctomapBuilderTest, ErrorsNameWhatIsWrong) {
  OctomapConfig c;
  c.clamp_min = 0.9;
  c.clamp_max = 0.8;
  auto bad = OctomapBuilder::Create(c);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("clamp_min"), std::string::npos) << bad.status().ToString();
  c = OctomapConfig{};
  c.resolution_m = 0.0;
  EXPECT_FALSE(OctomapBuilder::Create(c).ok());

  auto b = OctomapBuilder::Create(Config());
  ASSERT_TRUE(b.ok());
  CameraInfo cam = SmallCamera();
  const Image depth = FlatDepth(cam, 2.0);
  cam.width = 81;
  const Status s = b->Insert(depth, cam, LookingAlongX());
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("80x60"), std::string::npos) << s.ToString();
  Image rgb = depth;
  rgb.channels = 3;
  EXPECT_FALSE(b->Insert(rgb, SmallCamera(), LookingAlongX()).ok());
}

TEST(OctomapBuilderTest, FieldTableReachesEveryTunable) {
  std::vector<std::string> keys;
  for (const auto& f : OctomapConfig::Fields().infos()) keys.push_back(f.key);
  for (const char* k : {"resolution", "filter_leaf", "min_depth", "max_range", "pixel_stride", "source", "frame_stride",
                        "prob_hit", "prob_miss", "clamp_min", "clamp_max", "occupied_thresh", "camera_sensor"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
}

}  // namespace
}  // namespace locstudio
