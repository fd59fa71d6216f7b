#include "engine/vision/optical_flow.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "engine/core/check.h"

namespace locstudio {

namespace {

struct Track {
  cv::Point2f from, to;
  bool left = false;
};

Expected<cv::Mat> Grey(const Image& rgb) {
  if (rgb.empty() || rgb.type != PixelType::kU8 || (rgb.channels != 1 && rgb.channels != 3)) {
    return InvalidArgument("optical_flow: the colour image must be 1- or 3-channel U8, got " +
                           std::to_string(rgb.width) + "x" + std::to_string(rgb.height) + "x" +
                           std::to_string(rgb.channels));
  }
  auto* data = const_cast<std::uint8_t*>(rgb.data.data());
  if (rgb.channels == 1) return cv::Mat(rgb.height, rgb.width, CV_8UC1, data).clone();
  cv::Mat grey;
  cv::cvtColor(cv::Mat(rgb.height, rgb.width, CV_8UC3, data), grey, cv::COLOR_RGB2GRAY);
  return grey;
}

// Depth in metres at pixel (u, v), or NaN.
double DepthAt(const Image* depth, double depth_scale, float u, float v) {
  if (depth == nullptr) return std::numeric_limits<double>::quiet_NaN();
  const int x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(v));
  if (x < 0 || y < 0 || x >= depth->width || y >= depth->height) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t i =
      static_cast<std::size_t>(y) * static_cast<std::size_t>(depth->width) + static_cast<std::size_t>(x);
  if (depth->type == PixelType::kU16) {
    std::uint16_t raw;
    std::memcpy(&raw, depth->data.data() + 2 * i, 2);
    return raw == 0 ? std::numeric_limits<double>::quiet_NaN() : raw / depth_scale;
  }
  float z;
  std::memcpy(&z, depth->data.data() + 4 * i, 4);
  return z > 0.0f ? static_cast<double>(z) : std::numeric_limits<double>::quiet_NaN();
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

// Step 1: Shi-Tomasi corners of one side of `prev` (columns [x0, x1)).
void SideCorners(const cv::Mat& prev, int x0, int x1, const OpticalFlowConfig& c, std::vector<cv::Point2f>* out) {
  if (x1 <= x0) return;
  cv::Mat mask = cv::Mat::zeros(prev.size(), CV_8UC1);
  mask(cv::Rect(x0, 0, x1 - x0, prev.rows)).setTo(255);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(prev, corners, c.max_corners, c.quality, c.min_distance_px, mask);
  out->insert(out->end(), corners.begin(), corners.end());
}

// Step 2: pyramidal Lucas-Kanade (Eqs. 1-4 per window) and the
// forward-backward check.
std::vector<Track> TrackCorners(const cv::Mat& prev, const cv::Mat& cur, const OpticalFlowConfig& c, int left_end) {
  std::vector<cv::Point2f> from;
  const int side = static_cast<int>(std::lround(c.side_fraction * prev.cols));
  SideCorners(prev, 0, side, c, &from);
  SideCorners(prev, prev.cols - side, prev.cols, c, &from);
  std::vector<Track> tracks;
  if (from.empty()) return tracks;
  const cv::Size window(c.window_px, c.window_px);
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  std::vector<cv::Point2f> to, back;
  std::vector<unsigned char> ok, ok_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev, cur, from, to, ok, err, window, c.pyramid_levels, term);
  const bool check = c.max_back_error_px > 0.0;
  if (check) cv::calcOpticalFlowPyrLK(cur, prev, to, back, ok_back, err, window, c.pyramid_levels, term);
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (ok[i] == 0) continue;
    if (check && (ok_back[i] == 0 || cv::norm(back[i] - from[i]) > c.max_back_error_px)) continue;
    tracks.push_back({from[i], to[i], from[i].x < static_cast<float>(left_end)});
  }
  return tracks;
}

}  // namespace

const char* FlowDirectionName(FlowDirection direction) {
  switch (direction) {
    case FlowDirection::kStop: return "stop";
    case FlowDirection::kForward: return "forward";
    case FlowDirection::kBack: return "back";
    case FlowDirection::kLeft: return "left";
    case FlowDirection::kRight: return "right";
  }
  return "unknown";
}

const FieldTable<OpticalFlowConfig>& OpticalFlowConfig::Fields() {
  using C = OpticalFlowConfig;
  static const auto table =
      FieldTable<C>()
          .Double("threshold", &C::threshold_px, "px", 0.0, 100.0,
                  "T of Algorithm 1: mean x-flow per side (px per frame) that counts as motion")
          .Double("side_fraction", &C::side_fraction, "", 0.05, 0.5, "share of the image width each side covers")
          .Int("max_corners", &C::max_corners, "", 1, 5000, "Shi-Tomasi corners per side")
          .Double("quality", &C::quality, "", 1e-4, 1.0, "corner quality relative to the best corner")
          .Double("min_distance", &C::min_distance_px, "px", 0.0, 1000.0, "smallest distance between two corners")
          .Int("window", &C::window_px, "px", 3, 101, "Lucas-Kanade window side (odd)")
          .Int("pyramid_levels", &C::pyramid_levels, "", 0, 8, "Lucas-Kanade pyramid levels above the image")
          .Double("max_back_error", &C::max_back_error_px, "px", 0.0, 100.0,
                  "forward-backward tracking error above which a track is dropped (0: no check)")
          .Int("min_tracks", &C::min_tracks, "", 0, 5000, "fewer tracks on a side: its mean flow counts as 0")
          .Double("min_offset", &C::min_offset_px, "px", 0.0, 10000.0,
                  "tracks nearer the principal point's column are not used for the velocity")
          .Double("min_depth", &C::min_depth_m, "m", 0.0, 100.0, "nearer depth readings are not used for the velocity")
          .Double("max_depth", &C::max_depth_m, "m", 0.01, 1000.0,
                  "deeper depth readings are not used for the velocity");
  return table;
}

Status OpticalFlowConfig::Validate() const {
  if (window_px % 2 == 0) return InvalidArgument("window: must be odd, got " + std::to_string(window_px));
  if (min_depth_m >= max_depth_m) return InvalidArgument("min_depth: must be below max_depth");
  return Status::Ok();
}

// Algorithm 1, lines 6-16, in the paper's order; "> T" is strict.
FlowDirection ClassifyFlow(double avg_vx_left, double avg_vx_right, double threshold) {
  const double t = threshold;
  if (avg_vx_left > t && avg_vx_right > t) return FlowDirection::kLeft;
  if (avg_vx_left < -t && avg_vx_right < -t) return FlowDirection::kRight;
  if (avg_vx_left < -t && avg_vx_right > t) return FlowDirection::kForward;
  if (avg_vx_left > t && avg_vx_right < -t) return FlowDirection::kBack;
  return FlowDirection::kStop;
}

struct OpticalFlowDirection::State {
  cv::Mat prev;
  Timestamp prev_stamp = 0;
  bool has_prev = false;
};

OpticalFlowDirection::OpticalFlowDirection(const OpticalFlowConfig& config, const CameraInfo& camera)
    : config_(config), camera_(camera), state_(std::make_unique<State>()) {
  const Status s = ValidateConfig(config, "optical_flow");
  LS_CHECK(s.ok()) << s.ToString();
}

OpticalFlowDirection::~OpticalFlowDirection() = default;
OpticalFlowDirection::OpticalFlowDirection(OpticalFlowDirection&&) noexcept = default;
OpticalFlowDirection& OpticalFlowDirection::operator=(OpticalFlowDirection&&) noexcept = default;

void OpticalFlowDirection::Reset() { *state_ = State{}; }

Expected<OpticalFlowValue> OpticalFlowDirection::Process(Timestamp stamp, const Image& rgb, const Image* depth) {
  if (camera_.fx <= 0.0) return InvalidArgument("optical_flow: the camera's fx must be positive");
  LS_ASSIGN_OR_RETURN(cv::Mat grey, Grey(rgb));
  if (depth != nullptr) {
    const bool typed = (depth->type == PixelType::kU16 || depth->type == PixelType::kF32) && depth->channels == 1;
    if (!typed || depth->width != rgb.width || depth->height != rgb.height) {
      return InvalidArgument("optical_flow: the depth image must be 1-channel U16 or F32 of the colour image's size");
    }
  }
  OpticalFlowValue out;
  out.stamp = stamp;
  State& s = *state_;
  const bool usable = s.has_prev && s.prev.size() == grey.size() && stamp > s.prev_stamp;
  if (!usable) {
    s.prev = std::move(grey);
    s.prev_stamp = stamp;
    s.has_prev = true;
    return out;
  }
  const double dt = StampToSeconds(stamp - s.prev_stamp);
  const int left_end = static_cast<int>(std::lround(config_.side_fraction * grey.cols));
  const std::vector<Track> tracks = TrackCorners(s.prev, grey, config_, left_end);

  // Step 3: the mean x-flow of each side (Algorithm 1, lines 2-5).
  double sum_left = 0.0, sum_right = 0.0;
  std::vector<double> speeds, yaw_rates;
  for (const Track& t : tracks) {
    const double du = static_cast<double>(t.to.x - t.from.x);
    (t.left ? sum_left : sum_right) += du;
    (t.left ? out.tracks_left : out.tracks_right) += 1;
    out.vectors.push_back({t.from.x, t.from.y, t.to.x - t.from.x, t.to.y - t.from.y});
    // Step 5: yaw rate (du of a pure turn is fx (1 + x^2) w dt at x = (u - cx) / fx).
    const double x = (static_cast<double>(t.from.x) - camera_.cx) / camera_.fx;
    yaw_rates.push_back(du / (camera_.fx * (1.0 + x * x) * dt));
    // Step 5: forward speed from the depth where the corner is now.
    const double offset = static_cast<double>(t.from.x) - camera_.cx;
    const double z = DepthAt(depth, camera_.depth_scale, t.to.x, t.to.y);
    if (std::abs(offset) < config_.min_offset_px || !(z >= config_.min_depth_m && z <= config_.max_depth_m)) continue;
    speeds.push_back(du * z / (offset * dt));
  }
  out.avg_vx_left_px = out.tracks_left >= std::max(1, config_.min_tracks) ? sum_left / out.tracks_left : 0.0;
  out.avg_vx_right_px = out.tracks_right >= std::max(1, config_.min_tracks) ? sum_right / out.tracks_right : 0.0;

  // Step 4: the direction (Algorithm 1, lines 6-16).
  out.direction = ClassifyFlow(out.avg_vx_left_px, out.avg_vx_right_px, config_.threshold_px);
  out.velocity_mps = depth == nullptr ? std::numeric_limits<double>::quiet_NaN() : Median(std::move(speeds));
  out.yaw_rate_rps = yaw_rates.empty() ? 0.0 : Median(std::move(yaw_rates));
  out.valid = true;
  s.prev = std::move(grey);
  s.prev_stamp = stamp;
  return out;
}

}  // namespace locstudio
