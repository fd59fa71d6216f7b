#include "engine/vision/keyframe_pnp.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "engine/vision/cv_pose.h"

namespace locstudio {

const FieldTable<KeyframePnpConfig>& KeyframePnpConfig::Fields() {
  using C = KeyframePnpConfig;
  static const auto table =
      FieldTable<C>()
          .Int("min_inliers", &C::min_inliers, "", 3, 10000,
               "the PnP pose is used only with more RANSAC inliers than this (Sec. 5.3: 12)")
          .Int("max_hamming", &C::max_hamming, "bits", 0, 256,
               "a query descriptor's nearest farther than this: no match")
          .Double("ratio", &C::ratio, "", 0.0, 1.0, "nearest / second-nearest Hamming distance at most this (Lowe)")
          .Double("reprojection", &C::reprojection_px, "px", 0.1, 100.0, "RANSAC inlier threshold")
          .Int("ransac_iterations", &C::ransac_iterations, "", 1, 100000, "RANSAC iterations");
  return table;
}

Status KeyframePnpConfig::Validate() const {
  if (min_inliers < 3) return InvalidArgument("min_inliers: must be >= 3, got " + std::to_string(min_inliers));
  if (!(ratio > 0.0 && ratio <= 1.0)) return InvalidArgument("ratio: must be in (0, 1]");
  if (!(reprojection_px > 0.0)) return InvalidArgument("reprojection: must be > 0 px");
  if (ransac_iterations < 1) return InvalidArgument("ransac_iterations: must be >= 1");
  return Status::Ok();
}

namespace {

// Hamming distance of two ORB descriptors.
int Hamming(const OrbDescriptor& a, const OrbDescriptor& b) {
  int bits = 0;
  for (std::size_t i = 0; i < kOrbDescriptorBytes; i += 8) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, a.data() + i, 8);
    std::memcpy(&y, b.data() + i, 8);
    bits += __builtin_popcountll(x ^ y);
  }
  return bits;
}

struct Nearest {
  int best = std::numeric_limits<int>::max(), second = std::numeric_limits<int>::max();
  std::size_t at = 0;
};

// The nearest and second-nearest keyframe descriptors (with a 3-D point) of each query descriptor.
void NearestOf(const OrbFeatures& query, const Keyframe& keyframe, std::vector<Nearest>* out) {
  out->assign(query.descriptors.size(), Nearest{});
  for (std::size_t q = 0; q < query.descriptors.size(); ++q) {
    Nearest& n = (*out)[q];
    for (std::size_t k = 0; k < keyframe.descriptors.size(); ++k) {
      if (!keyframe.points_map[k]) continue;
      const int d = Hamming(query.descriptors[q], keyframe.descriptors[k]);
      if (d < n.best) {
        n.second = n.best, n.best = d, n.at = k;
      } else if (d < n.second) {
        n.second = d;
      }
    }
  }
}

// The same compiled for the CPU's popcnt instruction (flatten: Hamming
// inlined, so its bit count is the instruction; the portable build counts
// bits in a library call, which made the matching the larger part of a
// refinement).
__attribute__((target("popcnt"), flatten)) void NearestPopcnt(const OrbFeatures& query, const Keyframe& keyframe,
                                                              std::vector<Nearest>* out) {
  NearestOf(query, keyframe, out);
}

std::vector<Nearest> NearestDescriptors(const OrbFeatures& query, const Keyframe& keyframe) {
  static const bool popcnt = __builtin_cpu_supports("popcnt");
  std::vector<Nearest> out;
  if (popcnt) {
    NearestPopcnt(query, keyframe, &out);
  } else {
    NearestOf(query, keyframe, &out);
  }
  return out;
}

}  // namespace

Expected<KeyframePnpResult> RefineAgainstKeyframe(const OrbFeatures& query, const CameraInfo& camera,
                                                  const Pose3& T_base_camera, const Keyframe& keyframe,
                                                  const KeyframePnpConfig& config) {
  LS_RETURN_IF_ERROR(keyframe.Validate());
  if (!(camera.fx > 0.0 && camera.fy > 0.0))
    return InvalidArgument("keyframe PnP: the query camera's fx, fy must be > 0");
  if (query.descriptors.size() != query.keypoints.size()) {
    return InvalidArgument("keyframe PnP: the query has " + std::to_string(query.keypoints.size()) + " keypoints and " +
                           std::to_string(query.descriptors.size()) + " descriptors");
  }
  KeyframePnpResult r;
  r.T_map_base = keyframe.T_map_base;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  const std::vector<Nearest> nearest = NearestDescriptors(query, keyframe);
  for (std::size_t q = 0; q < nearest.size(); ++q) {
    const Nearest& n = nearest[q];
    if (n.best > config.max_hamming || !(n.best < config.ratio * n.second)) continue;
    const Eigen::Vector3d& p = *keyframe.points_map[n.at];
    object.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    image.emplace_back(query.keypoints[q].x_px, query.keypoints[q].y_px);
  }
  r.matches = static_cast<int>(object.size());
  if (r.matches <= config.min_inliers) return r;  // more than min_inliers inliers cannot come from fewer matches
  const cv::Matx33d K(camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  // SQPnP asserts on a minimal sample whose points nearly coincide (a
  // cv::Exception from inside RANSAC): no pose then, as when RANSAC fails.
  try {
    if (!cv::solvePnPRansac(object, image, K, camera.distortion, rvec, tvec, false, config.ransac_iterations,
                            static_cast<float>(config.reprojection_px), 0.99, inliers, cv::SOLVEPNP_SQPNP)) {
      return r;
    }
  } catch (const cv::Exception&) {
    return r;
  }
  r.inliers = static_cast<int>(inliers.size());
  if (r.inliers <= config.min_inliers) return r;
  std::vector<cv::Point3f> object_in;
  std::vector<cv::Point2f> image_in;
  for (const int i : inliers) {
    object_in.push_back(object[static_cast<std::size_t>(i)]);
    image_in.push_back(image[static_cast<std::size_t>(i)]);
  }
  cv::solvePnPRefineLM(object_in, image_in, K, camera.distortion, rvec, tvec);
  const Pose3 T_map_camera = PoseFromRvecTvec(rvec, tvec).Inverse();  // PnP maps map points into the camera
  r.T_map_base = T_map_camera * T_base_camera.Inverse();
  r.refined = true;
  return r;
}

}  // namespace locstudio
