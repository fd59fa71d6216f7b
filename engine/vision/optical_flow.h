#pragma once
// OpticalFlowDirection: the optical-flow node of Kang & Lee, "Robust robot
// localization with visually adaptive consensus filters in dynamic corridor
// environments", Sec. 3.2, Algorithm 1 (Eqs. 1-4 are the Lucas-Kanade
// least squares that cv::calcOpticalFlowPyrLK solves per window).
//
// Per colour frame:
//  1. Shi-Tomasi corners in the left part (u < side_fraction * width) and
//     the right part (u > (1 - side_fraction) * width) of the image, at most
//     max_corners per side, re-detected every frame on the previous image.
//  2. Pyramidal Lucas-Kanade from the previous frame to this one; tracks
//     that fail, or whose back-tracked position misses the start by more
//     than max_back_error_px (our choice: the paper keeps every track), are
//     dropped.
//  3. Vx_left, Vx_right: the mean x-flow (px per frame) of each side's
//     tracks (Algorithm 1, lines 2-5).
//  4. The direction by threshold T (lines 6-16), ClassifyFlow below:
//     both sides > T: left; both < -T: right; left < -T and right > T
//     (expansion): forward; left > T and right < -T (contraction): back;
//     otherwise stop. A side with fewer than min_tracks tracks counts as 0
//     (our choice: a white wall gives no flow, not a direction).
//  5. v, the velocity Eq. (6) uses, in m/s (the paper is silent on its
//     scale; ours): a point at column u of the previous frame moving
//     straight ahead at V flows du = (u - cx) V dt / Z', Z' its depth in
//     this frame (exact for a pure translation along the optical axis), so
//     each track with valid depth (min_depth..max_depth, read in this
//     frame's depth image at the track's end) and |u - cx| >= min_offset_px
//     gives V_i = du Z' / ((u - cx) dt); v is their median (forward
//     positive, dt the interval between the two frames' stamps). Without a
//     depth image, or with no track that qualifies, v is NaN. The yaw rate
//     (for left/right) is the median over all tracks of
//     du / (fx (1 + x^2) dt), x = (u - cx) / fx (the x-flow of a turn about
//     the camera's vertical axis), with the sign of the base's yaw: both
//     sides flowing right (du > 0) is a turn to the left, yaw_rate > 0.
//  A frame whose size differs from the previous one's, or whose stamp is
//  not later, starts over (valid = false), as the first frame does.

#include <memory>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

enum class FlowDirection : int { kStop = 0, kForward = 1, kBack = 2, kLeft = 3, kRight = 4 };
const char* FlowDirectionName(FlowDirection direction);  // "stop", "forward", ...

struct OpticalFlowConfig {
  double threshold_px = 0.5;   // T of Algorithm 1: mean x-flow per side, px per frame
  double side_fraction = 0.4;  // width share of each side
  int max_corners = 100;       // per side
  double quality = 0.01;       // Shi-Tomasi quality relative to the best corner
  double min_distance_px = 10.0;
  int window_px = 21;  // Lucas-Kanade window (odd)
  int pyramid_levels = 3;
  double max_back_error_px = 1.0;  // forward-backward check; 0: off
  int min_tracks = 6;              // per side, else the side's mean counts as 0
  double min_offset_px = 40.0;     // |u - cx| of a track used for v
  double min_depth_m = 0.3;
  double max_depth_m = 8.0;

  static const FieldTable<OpticalFlowConfig>& Fields();
  Status Validate() const;
};

struct FlowVector {
  float u = 0.0f, v = 0.0f;    // where the corner was in the previous frame
  float du = 0.0f, dv = 0.0f;  // its motion to this frame, px
};

struct OpticalFlowValue {
  Timestamp stamp = 0;
  bool valid = false;  // false on the first frame (no previous image)
  double avg_vx_left_px = 0.0;
  double avg_vx_right_px = 0.0;
  int tracks_left = 0;
  int tracks_right = 0;
  FlowDirection direction = FlowDirection::kStop;
  double velocity_mps = 0.0;  // v (step 5); NaN without depth
  double yaw_rate_rps = 0.0;
  std::vector<FlowVector> vectors;
};

// Algorithm 1, lines 6-16.
FlowDirection ClassifyFlow(double avg_vx_left, double avg_vx_right, double threshold);

class OpticalFlowDirection {
 public:
  OpticalFlowDirection(const OpticalFlowConfig& config, const CameraInfo& camera);
  ~OpticalFlowDirection();
  OpticalFlowDirection(OpticalFlowDirection&&) noexcept;
  OpticalFlowDirection& operator=(OpticalFlowDirection&&) noexcept;

  void Reset();
  // `rgb`: 3-channel U8 or 1-channel U8; `depth`: U16 raw (camera.depth_scale
  // per metre) or F32 metres, or null. An error for an image it cannot use.
  Expected<OpticalFlowValue> Process(Timestamp stamp, const Image& rgb, const Image* depth);

 private:
  struct State;
  OpticalFlowConfig config_;
  CameraInfo camera_;
  std::unique_ptr<State> state_;
};

}  // namespace locstudio
