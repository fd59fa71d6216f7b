#include "engine/vision/rgbd_vo_opencv.h"

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

namespace locstudio {

namespace {

Eigen::Matrix4d ToEigen(const cv::Mat& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = m.at<double>(r, c);
  }
  return out;
}

template <typename T>
cv::Ptr<cv::rgbd::Odometry> Limited(cv::Ptr<T> odometry, const OpenCvRgbdOdometryConfig& c) {
  odometry->setMaxTranslation(c.max_translation_m);
  odometry->setMaxRotation(c.max_rotation_deg);
  return odometry;
}

cv::Ptr<cv::rgbd::Odometry> MakeOdometry(const OpenCvRgbdOdometryConfig& c, const cv::Mat& K) {
  const auto min_d = static_cast<float>(c.min_depth_m), max_d = static_cast<float>(c.max_depth_m);
  const auto diff = static_cast<float>(c.max_depth_diff_m), part = static_cast<float>(c.max_points_part);
  switch (c.method) {
    case OpenCvOdometryMethod::kRgbd:
      return Limited(cv::rgbd::RgbdOdometry::create(K, min_d, max_d, diff, {}, {}, part), c);
    case OpenCvOdometryMethod::kIcp: return Limited(cv::rgbd::ICPOdometry::create(K, min_d, max_d, diff, part), c);
    case OpenCvOdometryMethod::kRgbdIcp:
      return Limited(cv::rgbd::RgbdICPOdometry::create(K, min_d, max_d, diff, part), c);
  }
  return nullptr;
}

}  // namespace

struct OpenCvRgbdOdometry::Impl {
  cv::Ptr<cv::rgbd::Odometry> odometry;
  cv::Ptr<cv::rgbd::OdometryFrame> previous;
};

const FieldTable<OpenCvRgbdOdometryConfig>& OpenCvRgbdOdometryConfig::Fields() {
  using C = OpenCvRgbdOdometryConfig;
  static const auto table =
      FieldTable<C>()
          .Enum("method", &C::method,
                {{"rgbd", OpenCvOdometryMethod::kRgbd},
                 {"icp", OpenCvOdometryMethod::kIcp},
                 {"rgbd_icp", OpenCvOdometryMethod::kRgbdIcp}},
                "cv::rgbd odometry: rgbd (dense photometric), icp (point-to-plane) or rgbd_icp (both)")
          .Double("min_depth", &C::min_depth_m, "m", 0.0, 100.0, "nearer pixels are not used")
          .Double("max_depth", &C::max_depth_m, "m", 0.01, 1000.0, "deeper pixels are not used")
          .Double("max_depth_diff", &C::max_depth_diff_m, "m", 0.001, 10.0,
                  "correspondences with a larger depth difference are dropped")
          .Double("max_points_part", &C::max_points_part, "", 0.001, 1.0, "share of the pixels used")
          .Double("max_translation", &C::max_translation_m, "m", 0.001, 100.0, "a larger frame-to-frame step fails")
          .Double("max_rotation", &C::max_rotation_deg, "deg", 0.1, 180.0, "a larger frame-to-frame turn fails");
  return table;
}

Status OpenCvRgbdOdometryConfig::Validate() const {
  if (min_depth_m >= max_depth_m) return InvalidArgument("min_depth: must be below max_depth");
  return Status::Ok();
}

Expected<std::unique_ptr<OpenCvRgbdOdometry>> OpenCvRgbdOdometry::Create(const OpenCvRgbdOdometryConfig& config,
                                                                         const CameraInfo& camera) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "vo_opencv_rgbd"));
  if (camera.fx <= 0 || camera.fy <= 0 || camera.width <= 0 || camera.height <= 0 || camera.depth_scale <= 0) {
    return InvalidArgument("vo_opencv_rgbd: camera intrinsics need positive fx, fy, size and depth_scale");
  }
  KeepImageBuffersInHeap();
  return std::unique_ptr<OpenCvRgbdOdometry>(new OpenCvRgbdOdometry(config, camera));
}

OpenCvRgbdOdometry::OpenCvRgbdOdometry(const OpenCvRgbdOdometryConfig& config, const CameraInfo& camera)
    : config_(config), camera_(camera), impl_(std::make_unique<Impl>()) {
  const cv::Mat K = (cv::Mat_<float>(3, 3) << static_cast<float>(camera.fx), 0.0f, static_cast<float>(camera.cx), 0.0f,
                     static_cast<float>(camera.fy), static_cast<float>(camera.cy), 0.0f, 0.0f, 1.0f);
  impl_->odometry = MakeOdometry(config, K);
}

OpenCvRgbdOdometry::~OpenCvRgbdOdometry() = default;

void OpenCvRgbdOdometry::Reset(const Pose3& T_world_camera) {
  T_world_camera_ = T_world_camera;
  impl_->previous.release();
}

Expected<VoFrameResult> OpenCvRgbdOdometry::Track(const Image& rgb, const Image& depth) {
  if (rgb.channels != 3 || rgb.type != PixelType::kU8 || depth.channels != 1 || depth.type != PixelType::kU16 ||
      rgb.width != depth.width || rgb.height != depth.height || rgb.width != camera_.width ||
      rgb.height != camera_.height) {
    return InvalidArgument("vo_opencv_rgbd: expected 8-bit RGB and 16-bit depth images of " +
                           std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  }
  const cv::Mat colour(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  const cv::Mat raw(depth.height, depth.width, CV_16UC1, const_cast<std::uint8_t*>(depth.data.data()));
  cv::Mat grey, metres;
  cv::cvtColor(colour, grey, cv::COLOR_RGB2GRAY);
  raw.convertTo(metres, CV_32FC1, 1.0 / camera_.depth_scale);
  cv::Ptr<cv::rgbd::OdometryFrame> frame = cv::rgbd::OdometryFrame::create(grey, metres);
  impl_->odometry->prepareFrameCache(frame, cv::rgbd::OdometryFrame::CACHE_ALL);
  VoFrameResult r;
  r.T_world_camera = T_world_camera_;
  if (!impl_->previous) {
    impl_->previous = frame;
    r.outcome = VoFrameResult::Outcome::kInitialized;
    return r;
  }
  cv::Mat Rt;
  const bool ok = impl_->odometry->compute(impl_->previous, frame, Rt);
  impl_->previous = frame;
  if (!ok || Rt.empty()) return r;
  const Pose3 T_cur_prev = Pose3::FromMatrix(ToEigen(Rt));
  T_world_camera_ = T_world_camera_ * T_cur_prev.Inverse();
  r.T_world_camera = T_world_camera_;
  r.outcome = VoFrameResult::Outcome::kTracked;
  return r;
}

}  // namespace locstudio
