#include "engine/vision/rgbd_vo.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <limits>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/vision/cv_pose.h"

namespace locstudio {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A frame's keypoints with depth: pixel, descriptor row, 3-D point in the camera frame.
struct Features {
  std::vector<cv::Point2f> pixels;
  std::vector<cv::Point3f> points;
  cv::Mat descriptors;  // one 32-byte row per keypoint
};

// A keyframe of the local map: the same, with the points in the world frame.
struct MapKeyframe {
  Pose3 T_world_camera;
  std::vector<cv::Point2f> pixels;
  std::vector<cv::Point3f> points_world;
  cv::Mat descriptors;
};

// Per keypoint of the frame: its best match in the local map.
struct Match {
  int query = -1;
  int keyframe = -1;
  int train = -1;
  float distance = std::numeric_limits<float>::infinity();
};

std::uint16_t DepthAt(const Image& depth, int u, int v) {
  std::uint16_t raw = 0;
  std::memcpy(&raw, depth.data.data() + 2 * (static_cast<std::size_t>(v) * depth.width + u), sizeof raw);
  return raw;
}

// Step 2: the raw depth at the sub-pixel keypoint, or 0 if unreachable.
double DepthOfKeypoint(const Image& depth, const cv::Point2f& p, const RgbdVoConfig& c, double depth_scale) {
  const int u0 = static_cast<int>(std::floor(p.x)), v0 = static_cast<int>(std::floor(p.y));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= depth.width || v0 + 1 >= depth.height) return 0.0;
  const int uc = static_cast<int>(std::lround(p.x)), vc = static_cast<int>(std::lround(p.y));
  const double centre = DepthAt(depth, uc, vc);
  if (centre <= 0.0) return 0.0;
  const int r = std::max(c.depth_edge_px, 1);  // at least the four bilinear readings
  const double tolerance = c.depth_edge_ratio * centre;
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      const int x = std::clamp(uc + du, 0, depth.width - 1), y = std::clamp(vc + dv, 0, depth.height - 1);
      const double d = DepthAt(depth, x, y);
      if (d <= 0.0 || (c.depth_edge_px > 0 && std::abs(d - centre) > tolerance)) return 0.0;
    }
  }
  const double fu = static_cast<double>(p.x) - u0, fv = static_cast<double>(p.y) - v0;
  const double raw = (1 - fv) * ((1 - fu) * DepthAt(depth, u0, v0) + fu * DepthAt(depth, u0 + 1, v0)) +
                     fv * ((1 - fu) * DepthAt(depth, u0, v0 + 1) + fu * DepthAt(depth, u0 + 1, v0 + 1));
  const double z = raw / depth_scale;
  return z < c.min_depth_m || z > c.max_depth_m ? 0.0 : raw;
}

int SolverFlag(VoPnpSolver s) {
  switch (s) {
    case VoPnpSolver::kAp3p: return cv::SOLVEPNP_AP3P;
    case VoPnpSolver::kP3p: return cv::SOLVEPNP_P3P;
    case VoPnpSolver::kEpnp: return cv::SOLVEPNP_EPNP;
  }
  return cv::SOLVEPNP_AP3P;
}

cv::Point3f ToWorld(const Pose3& T, const cv::Point3f& p) {
  const Eigen::Vector3d w = T * Eigen::Vector3d(p.x, p.y, p.z);
  return {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())};
}

Status CheckImages(const Image& rgb, const Image& depth, const CameraInfo& camera) {
  if (rgb.channels != 3 || rgb.type != PixelType::kU8) return InvalidArgument("vo: colour image is not 8-bit RGB");
  if (depth.channels != 1 || depth.type != PixelType::kU16) return InvalidArgument("vo: depth image is not 16-bit");
  if (depth.width != rgb.width || depth.height != rgb.height || rgb.width != camera.width ||
      rgb.height != camera.height) {
    return InvalidArgument("vo: colour " + std::to_string(rgb.width) + "x" + std::to_string(rgb.height) + ", depth " +
                           std::to_string(depth.width) + "x" + std::to_string(depth.height) + " and camera " +
                           std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                           " differ (the depth must be registered to the colour image)");
  }
  return Status::Ok();
}

}  // namespace

struct RgbdVo::Impl {
  cv::Ptr<cv::ORB> orb;        // detector + descriptor (detector: orb)
  cv::Ptr<cv::ORB> describer;  // BRIEF at angle 0 for GFTT corners (one level)
  cv::Mat K;
  cv::Mat grey;
  std::deque<MapKeyframe> map;
  int failures = 0;
  std::optional<Pose3> velocity;  // T_prev^-1 * T_cur of the last tracked step (kept over failed frames)

  Features Detect(const Image& rgb, const Image& depth, const RgbdVoConfig& c, const CameraInfo& cam);
  std::vector<Match> MatchMap(const Features& f, const RgbdVoConfig& c) const;
  std::vector<Match> InWindow(std::vector<Match> matches, const Features& f, const RgbdVoConfig& c,
                              const Pose3& T_world_camera_prev) const;
  void AddKeyframe(const Features& f, const Pose3& T_world_camera, const RgbdVoConfig& c);
  void Solve(const Features& f, const RgbdVoConfig& c, const Pose3& T_world_camera_prev, VoFrameResult* r) const;
};

// Steps 1-3.
Features RgbdVo::Impl::Detect(const Image& rgb, const Image& depth, const RgbdVoConfig& c, const CameraInfo& cam) {
  const cv::Mat colour(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::cvtColor(colour, grey, cv::COLOR_RGB2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  if (c.detector == VoDetector::kOrb) {
    orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  } else {
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(grey, corners, c.max_features, c.gftt_quality, c.gftt_min_distance);
    if (c.subpixel && !corners.empty()) {
      cv::cornerSubPix(grey, corners, cv::Size(3, 3), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.01));
    }
    keypoints.reserve(corners.size());
    for (const auto& p : corners) keypoints.emplace_back(p, 31.0f, 0.0f);
    if (!keypoints.empty()) describer->compute(grey, keypoints, descriptors);  // drops border keypoints
  }
  Features f;
  f.descriptors.reserve(keypoints.size());
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const cv::Point2f& p = keypoints[i].pt;
    const double u = p.x, v = p.y;
    const double raw = DepthOfKeypoint(depth, p, c, cam.depth_scale);
    if (raw <= 0.0) continue;
    const double z = raw / cam.depth_scale;
    f.pixels.push_back(p);
    f.points.emplace_back(static_cast<float>((u - cam.cx) * z / cam.fx), static_cast<float>((v - cam.cy) * z / cam.fy),
                          static_cast<float>(z));
    f.descriptors.push_back(descriptors.row(static_cast<int>(i)));
  }
  return f;
}

// Step 4: each keyframe on its own, then the best match per keypoint.
std::vector<Match> RgbdVo::Impl::MatchMap(const Features& f, const RgbdVoConfig& c) const {
  std::vector<Match> best(f.pixels.size());
  for (std::size_t k = 0; k < map.size(); ++k) {
    const MapKeyframe& kf = map[k];
    if (kf.descriptors.empty()) continue;
    auto offer = [&](const cv::DMatch& m) {
      if (m.distance > static_cast<float>(c.max_hamming)) return;
      Match& b = best[static_cast<std::size_t>(m.queryIdx)];
      if (m.distance < b.distance) b = {m.queryIdx, static_cast<int>(k), m.trainIdx, m.distance};
    };
    if (c.matching == VoMatching::kCrossCheck) {
      std::vector<cv::DMatch> matches;
      cv::BFMatcher(cv::NORM_HAMMING, true).match(f.descriptors, kf.descriptors, matches);
      for (const auto& m : matches) offer(m);
    } else {
      std::vector<std::vector<cv::DMatch>> knn;
      cv::BFMatcher(cv::NORM_HAMMING).knnMatch(f.descriptors, kf.descriptors, knn, 2);
      for (const auto& m : knn) {
        if (m.empty()) continue;
        if (m.size() == 1 || m[0].distance < static_cast<float>(c.ratio) * m[1].distance) offer(m[0]);
      }
    }
  }
  std::vector<Match> out;
  for (const Match& m : best) {
    if (m.query >= 0) out.push_back(m);
  }
  return out;
}

void RgbdVo::Impl::AddKeyframe(const Features& f, const Pose3& T_world_camera, const RgbdVoConfig& c) {
  MapKeyframe kf;
  kf.T_world_camera = T_world_camera;
  kf.pixels = f.pixels;
  kf.descriptors = f.descriptors.clone();
  kf.points_world.reserve(f.points.size());
  for (const auto& p : f.points) kf.points_world.push_back(ToWorld(T_world_camera, p));
  map.push_back(std::move(kf));
  while (static_cast<int>(map.size()) > c.local_map_keyframes) map.pop_front();
}

// Step 4's gate: while tracking, a match whose map point projects (at the
// constant-velocity prediction) farther than match_window from the keypoint
// is dropped (a poster's copy further down the corridor, say).
std::vector<Match> RgbdVo::Impl::InWindow(std::vector<Match> matches, const Features& f, const RgbdVoConfig& c,
                                          const Pose3& T_world_camera_prev) const {
  if (c.match_window_px <= 0.0 || failures > 0 || !velocity) return matches;
  const Pose3 T_camera_world = (T_world_camera_prev * *velocity).Inverse();
  const double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1), cx = K.at<double>(0, 2), cy = K.at<double>(1, 2);
  const double window2 = c.match_window_px * c.match_window_px;
  std::erase_if(matches, [&](const Match& m) {
    const cv::Point3f& w = map[static_cast<std::size_t>(m.keyframe)].points_world[static_cast<std::size_t>(m.train)];
    const Eigen::Vector3d p = T_camera_world * Eigen::Vector3d(w.x, w.y, w.z);
    if (p.z() <= 1e-6) return true;
    const cv::Point2f& k = f.pixels[static_cast<std::size_t>(m.query)];
    const double du = fx * p.x() / p.z() + cx - static_cast<double>(k.x);
    const double dv = fy * p.y() / p.z() + cy - static_cast<double>(k.y);
    return du * du + dv * dv > window2;
  });
  return matches;
}

// Steps 5-6: RANSAC PnP on the matches; r->outcome = kTracked when the pose holds.
void RgbdVo::Impl::Solve(const Features& f, const RgbdVoConfig& c, const Pose3& T_world_camera_prev,
                         VoFrameResult* r) const {
  const std::vector<Match> matches = InWindow(MatchMap(f, c), f, c, T_world_camera_prev);
  r->matches = static_cast<int>(matches.size());
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  object.reserve(matches.size());
  image.reserve(matches.size());
  for (const Match& m : matches) {
    const MapKeyframe& kf = map[static_cast<std::size_t>(m.keyframe)];
    object.push_back(kf.points_world[static_cast<std::size_t>(m.train)]);
    image.push_back(f.pixels[static_cast<std::size_t>(m.query)]);
    VoFrameResult::Mark& mark = r->marks[static_cast<std::size_t>(m.query)];
    mark.matched = true;
    mark.ref_u = kf.pixels[static_cast<std::size_t>(m.train)].x;
    mark.ref_v = kf.pixels[static_cast<std::size_t>(m.train)].y;
  }
  if (r->matches < c.min_inliers) return;
  r->ransac_iterations = RansacIterations(c.ransac_confidence, c.outlier_ratio, SampleSize(c.solver), c.max_iterations);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  const bool solved =
      cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, r->ransac_iterations,
                         static_cast<float>(c.inlier_threshold_px), c.ransac_confidence, inliers, SolverFlag(c.solver));
  if (!solved) return;
  r->inliers = static_cast<int>(inliers.size());
  for (const int i : inliers)
    r->marks[static_cast<std::size_t>(matches[static_cast<std::size_t>(i)].query)].inlier = true;
  if (r->inliers < c.min_inliers) return;
  if (c.refine) {
    std::vector<cv::Point3f> object_in;
    std::vector<cv::Point2f> image_in;
    for (const int i : inliers) {
      object_in.push_back(object[static_cast<std::size_t>(i)]);
      image_in.push_back(image[static_cast<std::size_t>(i)]);
    }
    cv::solvePnPRefineLM(object_in, image_in, K, cv::noArray(), rvec, tvec);
  }
  const Pose3 T_world_camera = PoseFromRvecTvec(rvec, tvec).Inverse();
  const Pose3 step = T_world_camera_prev.Inverse() * T_world_camera;
  if (step.translation().norm() > c.max_step_translation_m ||
      step.RotationAngle() * 180.0 / kPi > c.max_step_rotation_deg) {
    return;
  }
  // Off the constant-velocity prediction by more than the robot can accelerate.
  if (velocity && c.max_prediction_error_m > 0.0 &&
      (step.translation() - velocity->translation()).norm() > c.max_prediction_error_m * (1 + failures)) {
    return;
  }
  r->T_world_camera = T_world_camera;
  r->outcome = VoFrameResult::Outcome::kTracked;
}

const FieldTable<RgbdVoConfig>& RgbdVoConfig::Fields() {
  using C = RgbdVoConfig;
  static const auto table =
      FieldTable<C>()
          .Enum("detector", &C::detector, {{"gftt", VoDetector::kGftt}, {"orb", VoDetector::kOrb}},
                "keypoints: gftt (Shi-Tomasi corners + BRIEF, the paper's GFTT/BRIEF) or orb (oriented FAST + rBRIEF)")
          .Int("max_features", &C::max_features, "", 10, 10000, "keypoints detected per frame, at most")
          .Double("gftt_quality", &C::gftt_quality, "", 1e-4, 1.0, "GFTT: weakest corner kept, relative to the best")
          .Double("gftt_min_distance", &C::gftt_min_distance, "px", 1.0, 100.0, "GFTT: least distance between corners")
          .Bool("subpixel", &C::subpixel, "GFTT: refine corners to sub-pixel")
          .Double("min_depth", &C::min_depth_m, "m", 0.0, 100.0, "nearer readings give a keypoint no 3-D point")
          .Double("max_depth", &C::max_depth_m, "m", 0.01, 1000.0, "deeper readings give a keypoint no 3-D point")
          .Int("depth_edge_px", &C::depth_edge_px, "px", 0, 10,
               "no 3-D point where a reading this close is missing or off the keypoint's depth (0: no check)")
          .Double("depth_edge_ratio", &C::depth_edge_ratio, "", 0.0, 10.0,
                  "largest depth difference around a keypoint, as a share of its depth")
          .Enum("matching", &C::matching, {{"ratio", VoMatching::kRatio}, {"cross_check", VoMatching::kCrossCheck}},
                "descriptor matching: Lowe's ratio test or mutual nearest neighbours")
          .Double("match_window", &C::match_window_px, "px", 0.0, 10000.0,
                  "while tracking, drop matches this far from their constant-velocity prediction (0: off)")
          .Double("ratio", &C::ratio, "", 0.1, 1.0, "ratio test: best distance below this share of the second best")
          .Int("max_hamming", &C::max_hamming, "bit", 1, 256, "largest descriptor distance of a match")
          .Double("ransac_confidence", &C::ransac_confidence, "", 0.5, 0.999999, "P_ran of Eq. 9")
          .Double("outlier_ratio", &C::outlier_ratio, "", 0.0, 0.95, "o_ran of Eq. 7/9, assumed before the frame")
          .Int("max_iterations", &C::max_iterations, "", 1, 100000, "cap on the RANSAC iterations of Eq. 9")
          .Enum("solver", &C::solver,
                {{"ap3p", VoPnpSolver::kAp3p}, {"p3p", VoPnpSolver::kP3p}, {"epnp", VoPnpSolver::kEpnp}},
                "minimal PnP solver inside RANSAC (sample size m = 4, 4, 5)")
          .Double("inlier_threshold", &C::inlier_threshold_px, "px", 0.1, 50.0, "RANSAC inlier reprojection error")
          .Bool("refine", &C::refine, "refine the pose on the inliers (Levenberg-Marquardt)")
          .Int("min_features", &C::min_features, "", 4, 10000, "fewer keypoints with depth: the frame fails")
          .Int("min_inliers", &C::min_inliers, "", 4, 10000, "fewer RANSAC inliers: the frame fails")
          .Double("max_step_translation", &C::max_step_translation_m, "m", 0.0, 100.0,
                  "a larger jump from the previous frame fails the frame")
          .Double("max_prediction_error", &C::max_prediction_error_m, "m", 0.0, 100.0,
                  "a step this far from the constant-velocity prediction fails the frame (times 1 + failed frames "
                  "since the last tracked one; 0: off)")
          .Double("max_step_rotation", &C::max_step_rotation_deg, "deg", 0.0, 180.0,
                  "a larger turn from the previous frame fails the frame")
          .Int("local_map_keyframes", &C::local_map_keyframes, "", 1, 50, "keyframes of the local map tracked against")
          .Double("keyframe_distance", &C::keyframe_distance_m, "m", 0.0, 100.0,
                  "a new keyframe once the camera moved this far from the newest one")
          .Double("keyframe_rotation", &C::keyframe_rotation_deg, "deg", 0.0, 180.0, "or turned this much")
          .Int("keyframe_min_inliers", &C::keyframe_min_inliers, "", 0, 10000, "or its inliers fell below this")
          .Int("max_failures", &C::max_failures, "", 1, 100000,
               "failed frames in a row after which the local map restarts at the current pose");
  return table;
}

Status RgbdVoConfig::Validate() const {
  if (min_depth_m >= max_depth_m) return InvalidArgument("min_depth: must be below max_depth");
  if (min_inliers < SampleSize(solver)) return InvalidArgument("min_inliers: below the solver's sample size");
  return Status::Ok();
}

void KeepImageBuffersInHeap() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
  });
#endif
}

int SampleSize(VoPnpSolver solver) { return solver == VoPnpSolver::kEpnp ? 5 : 4; }

// Eq. (9) of the RGB-TOF paper, Sec. 3.2: N = log(1 - P) / log(1 - (1 - o)^m).
int RansacIterations(double p, double o, int m, int cap) {
  const double good_sample = std::pow(1.0 - o, m);  // u_ran^m, Eq. (7)-(8)
  if (good_sample >= 1.0) return 1;
  if (good_sample <= 0.0) return cap;
  const double n = std::ceil(std::log(1.0 - p) / std::log(1.0 - good_sample));
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(cap)));
}

Expected<std::unique_ptr<RgbdVo>> RgbdVo::Create(const RgbdVoConfig& config, const CameraInfo& camera) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "vo"));
  if (camera.fx <= 0 || camera.fy <= 0 || camera.width <= 0 || camera.height <= 0 || camera.depth_scale <= 0) {
    return InvalidArgument("vo: camera intrinsics need positive fx, fy, size and depth_scale");
  }
  KeepImageBuffersInHeap();
  return std::unique_ptr<RgbdVo>(new RgbdVo(config, camera));
}

RgbdVo::RgbdVo(const RgbdVoConfig& config, const CameraInfo& camera)
    : config_(config), camera_(camera), impl_(std::make_unique<Impl>()) {
  impl_->orb = cv::ORB::create(config.max_features);
  impl_->describer = cv::ORB::create(config.max_features, 1.2f, 1, 19, 0, 2, cv::ORB::HARRIS_SCORE, 31);
  impl_->K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
}

RgbdVo::~RgbdVo() = default;

void RgbdVo::Reset(const Pose3& T_world_camera) {
  T_world_camera_ = T_world_camera;
  impl_->map.clear();
  impl_->failures = 0;
  impl_->velocity.reset();
}

void RgbdVo::SetPose(const Pose3& T_world_camera) { T_world_camera_ = T_world_camera; }

int RgbdVo::keyframes() const { return static_cast<int>(impl_->map.size()); }

Expected<VoFrameResult> RgbdVo::Track(const Image& rgb, const Image& depth) {
  LS_RETURN_IF_ERROR(CheckImages(rgb, depth, camera_));
  const RgbdVoConfig& c = config_;
  const Features f = impl_->Detect(rgb, depth, c, camera_);
  VoFrameResult r;
  r.features = static_cast<int>(f.pixels.size());
  r.T_world_camera = T_world_camera_;
  r.marks.resize(f.pixels.size());
  for (std::size_t i = 0; i < f.pixels.size(); ++i) {
    r.marks[i] = {
        f.pixels[i].x, f.pixels[i].y, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN(),
        false,         false};
  }
  const bool enough = r.features >= c.min_features;
  if (impl_->map.empty()) {
    if (enough) {
      impl_->AddKeyframe(f, T_world_camera_, c);
      r.outcome = VoFrameResult::Outcome::kInitialized;
      r.new_keyframe = true;
    }
    return r;
  }
  if (enough) impl_->Solve(f, c, T_world_camera_, &r);
  if (r.outcome == VoFrameResult::Outcome::kTracked) {
    impl_->failures = 0;
    impl_->velocity = T_world_camera_.Inverse() * r.T_world_camera;
    T_world_camera_ = r.T_world_camera;
    const Pose3 from_kf = impl_->map.back().T_world_camera.Inverse() * r.T_world_camera;
    if (from_kf.translation().norm() >= c.keyframe_distance_m ||
        from_kf.RotationAngle() * 180.0 / kPi >= c.keyframe_rotation_deg || r.inliers < c.keyframe_min_inliers) {
      impl_->AddKeyframe(f, r.T_world_camera, c);
      r.new_keyframe = true;
    }
    return r;
  }
  if (++impl_->failures >= c.max_failures && enough) {
    // The old keyframes are out of view: start over at the caller's pose (still a failed step).
    impl_->map.clear();
    impl_->AddKeyframe(f, T_world_camera_, c);
    impl_->failures = 0;
    impl_->velocity.reset();
    r.new_keyframe = true;
  }
  return r;
}

}  // namespace locstudio
