// The 12-inlier rule of the relocalization paper's Sec. 5.3 on hand-made
// matches: a keyframe whose 3-D points the query sees exactly (noise-free
// projections through the default 640 x 480 camera) from a pose 0.3 m and
// 5 degrees away. More than 12 inliers: the PnP pose, which is the query's
// true pose; 12 or fewer: the keyframe's own pose. Outliers (matches whose
// keypoints are far from their point's projection) do not count.

#include "engine/vision/keyframe_pnp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

const Pose3 kQueryBase = Pose3::FromPose2(Pose2(0.3, -0.1, 5.0 * M_PI / 180.0));
// The optical frame (z ahead, x right, y down) on a base (x ahead, y left, z up), 1 m up.
const Pose3 kBaseCamera(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5), Eigen::Vector3d(0.1, 0.0, 1.0));

// `inliers` points seen exactly, then `outliers` matches with a wrong keypoint.
struct Case {
  Keyframe keyframe;
  OrbFeatures query;
};

Case Make(int inliers, int outliers) {
  Case c;
  c.keyframe.T_map_base = Pose3();  // the keyframe was taken at the origin
  c.keyframe.T_base_camera = kBaseCamera;
  c.keyframe.gist.assign(kKeyframeGistSize, 0.0f);
  const Pose3 T_camera_map = (kQueryBase * kBaseCamera).Inverse();
  const CameraInfo cam;
  for (int i = 0; i < inliers + outliers; ++i) {
    // Points 3-6 m ahead on a spread of heights and bearings (not coplanar).
    const Eigen::Vector3d p_map(3.0 + (i % 4), -1.5 + 0.23 * i - 3.0 * std::floor(0.23 * i / 3.0), 0.3 + 0.11 * (i % 13));
    const Eigen::Vector3d p_cam = T_camera_map * p_map;
    float u = static_cast<float>(cam.fx * p_cam.x() / p_cam.z() + cam.cx);
    float v = static_cast<float>(cam.fy * p_cam.y() / p_cam.z() + cam.cy);
    if (i >= inliers) u = 40.0f + 37.0f * static_cast<float>(i - inliers), v = 440.0f - 23.0f * (i - inliers);
    OrbDescriptor d{};
    for (std::size_t b = 0; b < d.size(); ++b) d[b] = static_cast<std::uint8_t>((i * 97 + b * 31 + i * b) & 0xff);
    c.keyframe.keypoints.push_back({u, v, 31.0f, 0.0f, 1.0f, 0});
    c.keyframe.descriptors.push_back(d);
    c.keyframe.points_map.push_back(p_map);
    c.query.keypoints.push_back({u, v, 31.0f, 0.0f, 1.0f, 0});
    c.query.descriptors.push_back(d);
  }
  return c;
}

KeyframePnpResult Refine(const Case& c) {
  auto r = RefineAgainstKeyframe(c.query, CameraInfo{}, kBaseCamera, c.keyframe, KeyframePnpConfig{});
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : KeyframePnpResult{};
}

TEST(KeyframePnpRuleTest, ThirteenInliersRefineToTheQueryPose) {
  const KeyframePnpResult r = Refine(Make(13, 0));
  EXPECT_EQ(r.matches, 13);
  EXPECT_EQ(r.inliers, 13);
  ASSERT_TRUE(r.refined);
  EXPECT_LT((r.T_map_base.translation() - kQueryBase.translation()).norm(), 1e-3);
  EXPECT_NEAR(r.T_map_base.ToPose2().yaw(), kQueryBase.ToPose2().yaw(), 1e-3);
}

TEST(KeyframePnpRuleTest, TwelveMatchesKeepTheKeyframePose) {
  const KeyframePnpResult r = Refine(Make(12, 0));
  EXPECT_EQ(r.matches, 12);
  EXPECT_FALSE(r.refined);
  EXPECT_LT(r.T_map_base.translation().norm(), 1e-12);  // the keyframe's pose, the origin
}

TEST(KeyframePnpRuleTest, OutliersDoNotCountAsInliers) {
  const KeyframePnpResult twelve = Refine(Make(12, 8));
  EXPECT_EQ(twelve.matches, 20);
  EXPECT_EQ(twelve.inliers, 12);
  EXPECT_FALSE(twelve.refined);
  const KeyframePnpResult thirteen = Refine(Make(13, 7));
  EXPECT_EQ(thirteen.inliers, 13);
  EXPECT_TRUE(thirteen.refined);
  EXPECT_LT((thirteen.T_map_base.translation() - kQueryBase.translation()).norm(), 1e-3);
}

}  // namespace
}  // namespace locstudio
