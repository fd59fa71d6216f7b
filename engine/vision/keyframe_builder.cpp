#include "engine/vision/keyframe_builder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace locstudio {

static_assert(kKeyframeGistSize == static_cast<std::size_t>(kGistSize), "maps/keyframe.h and gist.h agree");

namespace {

constexpr double kPi = 3.14159265358979323846;

// Step 5: the keypoint's 3-D point in the map frame, from the depth image
// (kU16, camera.depth_scale units per metre, registered to the colour image).
std::uint16_t DepthAt(const Image& depth, int u, int v) {
  std::uint16_t raw = 0;
  std::memcpy(&raw, depth.data.data() + 2 * (static_cast<std::size_t>(v) * depth.width + u), sizeof raw);
  return raw;
}

// Whether the depth around (u, v) is one surface: every reading within
// depth_edge_px is valid and within depth_edge_ratio * z of z (corners on a
// silhouette sit on a depth step, where the reading at the pixel may belong
// to either side).
bool OnOneSurface(const Image& depth, int u, int v, double z_raw, const KeyframeBuilderConfig& config) {
  const int r = config.depth_edge_px;
  const double tolerance = config.depth_edge_ratio * z_raw;
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      const int x = std::clamp(u + du, 0, depth.width - 1), y = std::clamp(v + dv, 0, depth.height - 1);
      const std::uint16_t d = DepthAt(depth, x, y);
      if (d == 0 || std::abs(d - z_raw) > tolerance) return false;
    }
  }
  return true;
}

std::optional<Eigen::Vector3d> BackProject(const OrbKeypoint& k, const Image& depth, const CameraInfo& camera,
                                           const Pose3& T_map_camera, const KeyframeBuilderConfig& config) {
  const int u = static_cast<int>(std::lround(k.x_px));
  const int v = static_cast<int>(std::lround(k.y_px));
  if (u < 0 || v < 0 || u >= depth.width || v >= depth.height) return std::nullopt;
  const std::uint16_t raw = DepthAt(depth, u, v);
  const double z = raw / camera.depth_scale;
  if (raw == 0 || z > config.max_depth_m) return std::nullopt;
  if (config.depth_edge_px > 0 && !OnOneSurface(depth, u, v, raw, config)) return std::nullopt;
  const double x_px = k.x_px;
  const double y_px = k.y_px;
  const Eigen::Vector3d p_camera((x_px - camera.cx) * z / camera.fx, (y_px - camera.cy) * z / camera.fy, z);
  return T_map_camera * p_camera;
}

Status CheckImages(const Image& rgb, const Image& depth, const CameraInfo& camera, Timestamp stamp) {
  const std::string at = "keyframes: frame at " + FormatSeconds(stamp) + " s: ";
  if (rgb.channels != 3 || rgb.type != PixelType::kU8) return InvalidArgument(at + "colour image is not 8-bit RGB");
  if (depth.channels != 1 || depth.type != PixelType::kU16) return InvalidArgument(at + "depth image is not 16-bit");
  if (depth.width != rgb.width || depth.height != rgb.height || rgb.width != camera.width ||
      rgb.height != camera.height) {
    return InvalidArgument(at + "colour " + std::to_string(rgb.width) + "x" + std::to_string(rgb.height) + ", depth " +
                           std::to_string(depth.width) + "x" + std::to_string(depth.height) + " and camera " +
                           std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                           " differ (the depth must be registered to the colour image)");
  }
  return Status::Ok();
}

// Steps 3-6 for one frame chosen as a keyframe.
Expected<Keyframe> MakeKeyframe(const RgbdFrame& frame, const Pose3& T_map_base, const Pose3& T_base_camera,
                                const CameraInfo& camera, const GistExtractor& gist,
                                const KeyframeBuilderConfig& config) {
  LS_ASSIGN_OR_RETURN(auto rgb, frame.Rgb());
  LS_ASSIGN_OR_RETURN(auto depth, frame.Depth());
  LS_RETURN_IF_ERROR(CheckImages(*rgb, *depth, camera, frame.stamp));
  Keyframe k;
  k.stamp = frame.stamp;
  k.camera = camera;
  k.T_map_base = T_map_base;
  k.T_base_camera = T_base_camera;
  LS_ASSIGN_OR_RETURN(const GistDescriptor g, gist.Compute(*rgb));
  k.gist.assign(g.values.begin(), g.values.end());
  OrbFeatures f = DetectOrbFeatures(*rgb, config);
  k.keypoints = std::move(f.keypoints);
  k.descriptors = std::move(f.descriptors);
  const Pose3 T_map_camera = k.T_map_camera();
  k.points_map.reserve(k.keypoints.size());
  for (const OrbKeypoint& kp : k.keypoints) {
    k.points_map.push_back(BackProject(kp, *depth, camera, T_map_camera, config));
  }
  LS_ASSIGN_OR_RETURN(k.rgb_png, EncodePng(*rgb));
  LS_ASSIGN_OR_RETURN(k.depth_png, EncodePng(*depth));
  return k;
}

}  // namespace

// Step 4: keypoints and their ORB descriptors in the grey image.
OrbFeatures DetectOrbFeatures(const Image& rgb, const KeyframeBuilderConfig& config) {
  const cv::Mat colour(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_RGB2GRAY);
  cv::Ptr<cv::ORB> orb = cv::ORB::create(config.orb_features);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  if (config.orb_detector == KeypointDetector::kOrb) {
    orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  } else {
    cv::GFTTDetector::create(config.orb_features)->detect(grey, keypoints);
    for (auto& k : keypoints) k.size = static_cast<float>(orb->getPatchSize());  // what rBRIEF describes
    orb->compute(grey, keypoints, descriptors);                                  // drops keypoints too near the border
  }
  OrbFeatures out;
  out.keypoints.reserve(keypoints.size());
  out.descriptors.resize(keypoints.size());
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const cv::KeyPoint& k = keypoints[i];
    out.keypoints.push_back({k.pt.x, k.pt.y, k.size, k.angle, k.response, k.octave});
    const std::uint8_t* row = descriptors.ptr<std::uint8_t>(static_cast<int>(i));
    std::copy(row, row + kOrbDescriptorBytes, out.descriptors[i].begin());
  }
  return out;
}

const FieldTable<KeyframeBuilderConfig>& KeyframeBuilderConfig::Fields() {
  using C = KeyframeBuilderConfig;
  static const auto table =
      FieldTable<C>()
          .Double("min_distance", &C::min_distance_m, "m", 0.0, 1000.0,
                  "a keyframe once the base moved this far since the last one (the paper's Δx)")
          .Double("min_rotation", &C::min_rotation_deg, "deg", 0.0, 360.0,
                  "or once it turned this much since the last one")
          .Double("min_interval", &C::min_interval_s, "s", 0.0, 1.0e6,
                  "or once this long passed since the last one (the paper's Δt)")
          .Int("orb_features", &C::orb_features, "", 1, 100000, "keypoints per keyframe, at most")
          .Double("min_image_std", &C::min_image_std, "", 0.0, 255.0,
                  "frames whose grey levels vary less than this (std) are blind: a covered lens, never a keyframe")
          .Enum("orb_detector", &C::orb_detector, {{"orb", KeypointDetector::kOrb}, {"gftt", KeypointDetector::kGftt}},
                "keypoint detector: orb (oriented FAST) or gftt (Shi-Tomasi corners); both described by ORB")
          .Double("max_depth", &C::max_depth_m, "m", 0.01, 1000.0, "deeper readings give a keypoint no 3-D point")
          .Int("depth_edge_px", &C::depth_edge_px, "px", 0, 10,
               "no 3-D point where a reading this close is missing or off the keypoint's depth (0: no check)")
          .Double("depth_edge_ratio", &C::depth_edge_ratio, "", 0.0, 10.0,
                  "largest depth difference around a keypoint, as a share of its depth")
          .String("camera_sensor", &C::camera_sensor, "extrinsics entry of the camera in the log")
          .Nested("gist", &C::gist);
  return table;
}

Status KeyframeBuilderConfig::Validate() const {
  if (camera_sensor.empty()) return InvalidArgument("camera_sensor: empty (name the camera's extrinsics entry)");
  return Status::Ok();
}

bool IsKeyframe(const Pose3& T_map_base_last, Timestamp stamp_last, const Pose3& T_map_base, Timestamp stamp,
                const KeyframeBuilderConfig& config) {
  const Pose3 delta = T_map_base_last.Inverse() * T_map_base;
  return delta.translation().norm() >= config.min_distance_m ||
         delta.RotationAngle() * 180.0 / kPi >= config.min_rotation_deg ||
         StampToSeconds(stamp - stamp_last) >= config.min_interval_s;
}

Expected<KeyframeLibraryResult> BuildKeyframeLibrary(const LogSource& log, const Trajectory& T_map_base,
                                                     const KeyframeBuilderConfig& config, const ProgressFn& progress,
                                                     const CancelToken* cancel) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "keyframes"));
  const SensorLogInfo& info = log.info();
  if (!info.has_camera) return InvalidArgument("keyframes: the log has no camera");
  LS_ASSIGN_OR_RETURN(const Pose3 T_base_camera, info.ExtrinsicsOf(config.camera_sensor, "keyframes.camera_sensor"));
  LS_ASSIGN_OR_RETURN(const GistExtractor gist, GistExtractor::Create(config.gist));
  KeyframeLibraryResult result;
  std::optional<std::pair<Pose3, Timestamp>> last;  // pose and stamp of the last keyframe
  LS_ASSIGN_OR_RETURN(auto stream, log.Open());
  while (const SensorEvent* e = stream->Next()) {
    const auto* frame = std::get_if<RgbdFrame>(e);
    if (frame == nullptr) continue;
    if (cancel != nullptr && cancel->cancelled()) return Cancelled("keyframes: cancelled");
    ++result.frames;
    // Step 1: the pose; step 2: the rule.
    const std::optional<Pose3> T = T_map_base.At(frame->stamp);
    if (!T) {
      ++result.frames_without_pose;
      continue;
    }
    if (last && !IsKeyframe(last->first, last->second, *T, frame->stamp, config)) continue;
    // Blind frames are no keyframes (the header); the next seeing frame is due.
    LS_ASSIGN_OR_RETURN(auto rgb, frame->Rgb());
    if (GreyLevelStd(*rgb) < config.min_image_std) {
      ++result.frames_blind;
      continue;
    }
    LS_ASSIGN_OR_RETURN(Keyframe k, MakeKeyframe(*frame, *T, T_base_camera, info.camera, gist, config));
    k.id = static_cast<std::int64_t>(result.keyframes.size());
    result.points += k.PointCount();
    result.keyframes.push_back(std::move(k));
    last = {{*T, frame->stamp}};
    ReportProgress(progress, stream->Fraction(), "keyframes");
  }
  LS_RETURN_IF_ERROR(stream->status());
  ReportProgress(progress, 1.0, "keyframes");
  return result;
}

}  // namespace locstudio
