#include "tests/maps/lsmap_test_maps.h"

#include <gtest/gtest.h>

#include <sstream>

namespace locstudio::testing {

namespace {

Image RandomImage(Rng& rng, int side, int channels, PixelType type) {
  Image im;
  im.width = side;
  im.height = side;
  im.channels = channels;
  im.type = type;
  im.data.resize(static_cast<std::size_t>(side * side) * im.BytesPerPixel());
  for (auto& b : im.data) b = static_cast<std::uint8_t>(rng.UniformInt(0, 255));
  return im;
}

OccupancyGrid RandomGrid(Rng& rng, int w, int h, const Pose2& origin) {
  OccupancyGrid g(w, h, 0.05, origin);
  for (auto& c : g.mutable_cells()) c = static_cast<std::int8_t>(rng.UniformInt(-1, 100));
  return g;
}

Pose3 RandomPose(Rng& rng) {
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(rng.Gaussian(0, 1), rng.Gaussian(0, 1), rng.Gaussian(0, 1), rng.Gaussian(0, 1)).normalized();
  return Pose3(q, Eigen::Vector3d(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(0, 1)));
}

bool SamePose(const Pose3& a, const Pose3& b) {
  return a.translation() == b.translation() && a.rotation().coeffs() == b.rotation().coeffs();
}

bool SameGrid(const OccupancyGrid& a, const OccupancyGrid& b) {
  return a == b && a.resolution() == b.resolution() && a.origin().x() == b.origin().x() &&
         a.origin().y() == b.origin().y() && a.origin().yaw() == b.origin().yaw();
}

std::string KeyframeDifference(const Keyframe& a, const Keyframe& b) {
  if (a.id != b.id) return "id";
  if (a.stamp != b.stamp) return "stamp";
  const CameraInfo &ca = a.camera, &cb = b.camera;
  if (ca.width != cb.width || ca.height != cb.height || ca.fx != cb.fx || ca.fy != cb.fy || ca.cx != cb.cx ||
      ca.cy != cb.cy || ca.distortion != cb.distortion || ca.depth_scale != cb.depth_scale) {
    return "camera";
  }
  if (!SamePose(a.T_map_base, b.T_map_base)) return "T_map_base";
  if (!SamePose(a.T_base_camera, b.T_base_camera)) return "T_base_camera";
  if (a.rgb_png != b.rgb_png) return "rgb_png";
  if (a.depth_png != b.depth_png) return "depth_png";
  if (a.gist != b.gist) return "gist";
  if (a.keypoints != b.keypoints) return "keypoints";
  if (a.descriptors != b.descriptors) return "descriptors";
  if (a.points_map != b.points_map) return "points_map";
  return "";
}

}  // namespace

Keyframe SyntheticKeyframe(Rng& rng, std::int64_t id, const std::string& rgb_png, const std::string& depth_png) {
  Keyframe k;
  k.id = id;
  k.stamp = 1'700'000'000'000'000'000 + id * 333'000'000;
  k.camera.fx = 525.0 + rng.Uniform(-1, 1);
  k.camera.distortion = {rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), 0.0, 0.0, rng.Uniform(-0.01, 0.01)};
  k.T_map_base = RandomPose(rng);
  k.T_base_camera = RandomPose(rng);
  k.rgb_png = rgb_png;
  k.depth_png = depth_png;
  k.gist.resize(kKeyframeGistSize);
  for (float& g : k.gist) g = static_cast<float>(rng.Uniform(0, 0.3));
  const int n = static_cast<int>(rng.UniformInt(0, 40));
  for (int i = 0; i < n; ++i) {
    OrbKeypoint kp;
    kp.x_px = static_cast<float>(rng.Uniform(0, 640));
    kp.y_px = static_cast<float>(rng.Uniform(0, 480));
    kp.size_px = 31.0f;
    kp.angle_deg = static_cast<float>(rng.Uniform(0, 360));
    kp.response = static_cast<float>(rng.Uniform(0, 1e-3));
    kp.octave = static_cast<std::int32_t>(rng.UniformInt(0, 7));
    k.keypoints.push_back(kp);
    OrbDescriptor d;
    for (auto& b : d) b = static_cast<std::uint8_t>(rng.UniformInt(0, 255));
    k.descriptors.push_back(d);
    if (rng.Uniform() < 0.7) {
      k.points_map.emplace_back(Eigen::Vector3d(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(0, 3)));
    } else {
      k.points_map.emplace_back(std::nullopt);
    }
  }
  return k;
}

HybridMap SyntheticHybridMap(std::uint64_t seed, int keyframes, int image_side) {
  Rng rng(seed);
  HybridMap map;
  map.grids[kLocalizationGrid] = RandomGrid(rng, 120, 80, Pose2(-3.0, -2.0, 0.1));
  map.grids[kCostGrid] = RandomGrid(rng, 120, 80, Pose2(-3.0, -2.0, 0.1));
  for (int i = 0; i < keyframes; ++i) {
    const std::string rgb = EncodePng(RandomImage(rng, image_side, 3, PixelType::kU8)).value();
    const std::string depth = EncodePng(RandomImage(rng, image_side, 1, PixelType::kU16)).value();
    map.keyframes.push_back(SyntheticKeyframe(rng, 100 + 3 * i, rgb, depth));
  }
  std::string bt = "# Octomap OcTree binary file\nid OcTree\nres 0.05\nsize 3\ndata\n";
  for (int i = 0; i < 300; ++i) bt.push_back(static_cast<char>(rng.UniformInt(0, 255)));
  map.octomap_bt = bt;
  for (int i = 0; i < 5; ++i) {
    GroundTruthPoint p;
    p.name = "P" + std::to_string(i);
    p.stamp = 1000 + i;
    p.x_m = rng.Uniform(-3, 3);
    p.y_m = rng.Uniform(-2, 2);
    p.yaw_rad = rng.Uniform(-3, 3);
    p.has_yaw = i % 2 == 0;
    map.annotations.gt_points.push_back(p);
  }
  OccupancyGrid mask(120, 80, 0.05, Pose2(-3.0, -2.0, 0.1), OccupancyGrid::kFree);
  mask.Set(10, 10, OccupancyGrid::kOccupied);
  map.annotations.mask = mask;
  map.annotations.regions.push_back({"dock", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  map.annotations.regions.push_back({"glass wall", {{2, 0}, {2.5, 0.1}, {2.2, 1.5}}});
  map.provenance = {"logs/corridor.log",
                    std::string(64, 'a'),
                    "mapping:\n  resolution_m: 0.05\n",
                    0xfedcba9876543210ULL,
                    "0.1.0",
                    ""};
  return map;
}

::testing::AssertionResult SameMap(const HybridMap& a, const HybridMap& b) {
  if (a.grids.size() != b.grids.size()) return ::testing::AssertionFailure() << "grid count";
  for (const auto& [name, g] : a.grids) {
    const OccupancyGrid* other = b.Grid(name);
    if (other == nullptr || !SameGrid(g, *other)) return ::testing::AssertionFailure() << "grid " << name;
  }
  if (a.keyframes.size() != b.keyframes.size()) return ::testing::AssertionFailure() << "keyframe count";
  for (std::size_t i = 0; i < a.keyframes.size(); ++i) {
    const std::string diff = KeyframeDifference(a.keyframes[i], b.keyframes[i]);
    if (!diff.empty()) return ::testing::AssertionFailure() << "keyframe " << a.keyframes[i].id << ": " << diff;
  }
  if (a.octomap_bt != b.octomap_bt) return ::testing::AssertionFailure() << "octomap";
  const auto &pa = a.annotations.gt_points, &pb = b.annotations.gt_points;
  if (pa.size() != pb.size()) return ::testing::AssertionFailure() << "gt point count";
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (pa[i].name != pb[i].name || pa[i].stamp != pb[i].stamp || pa[i].x_m != pb[i].x_m || pa[i].y_m != pb[i].y_m ||
        pa[i].yaw_rad != pb[i].yaw_rad || pa[i].has_yaw != pb[i].has_yaw) {
      return ::testing::AssertionFailure() << "gt point " << i;
    }
  }
  if (a.annotations.mask.has_value() != b.annotations.mask.has_value() ||
      (a.annotations.mask && !SameGrid(*a.annotations.mask, *b.annotations.mask))) {
    return ::testing::AssertionFailure() << "mask";
  }
  if (a.annotations.regions != b.annotations.regions) return ::testing::AssertionFailure() << "regions";
  if (!(a.provenance == b.provenance)) return ::testing::AssertionFailure() << "provenance";
  return ::testing::AssertionSuccess();
}

}  // namespace locstudio::testing
