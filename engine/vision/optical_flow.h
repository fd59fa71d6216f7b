#pragma once
// OpticalFlowDirection: the optical-flow node of Kang & Lee, "Robust robot
// localization with visually adaptive consensus filters in dynamic corridor
// environments", Sec. 3.2, Algorithm 1 (Eqs. 1-4 are the Lucas-Kanade
// least squares that cv::calcOpticalFlowPyrLK solves per window).
//
// Per colour frame:
//  1. Shi-Tomasi corners in the left part (u < side_fraction * width) and
//     the right part (u > (1 - side_fraction) * width) of the image, at most
//     max_corners per side, re-detected every frame on the previous image
//     (our choice, for speed: found on its half-resolution copy, each strip
//     on its own, positions doubled; Lucas-Kanade then tracks them at full
//     resolution).
//  2. Pyramidal Lucas-Kanade from the previous frame to this one (each
//     frame's pyramid built once, used as "next" and then as "previous");
//     tracks that fail, or whose back-tracked position misses the start by
//     more than max_back_error_px (our choice: the paper keeps every track),
//     are dropped. Defaults (11 px window, 2 levels above the image: motion
//     up to about 40 px a frame, 15 px at 0.5 rad/s and 30 Hz) keep a
//     640 x 480 frame near 1.5 ms on one core; a 15 px window costs 2.3 ms
//     and the back-tracking 0.7 ms (bench/vision_people_bench.cpp).
//  3. Vx_left, Vx_right: the mean x-flow (px per frame) of each side's
//     tracks (Algorithm 1, lines 2-5).
//  4. The direction by threshold T (lines 6-16), ClassifyFlow below:
//     both sides > T: left; both < -T: right; left < -T and right > T
//     (expansion): forward; left > T and right < -T (contraction): back;
//     otherwise stop. A side with fewer than min_tracks tracks counts as 0
//     (our choice: a white wall gives no flow, not a direction).
//  5. The yaw rate and v, the velocity Eq. (6) uses, in m/s (the paper is
//     silent on their scale; ours). A point at column u of the previous
//     frame, x = (u - cx) / fx, at depth Z' in this frame, flows
//     du = fx (1 + x^2) dt w + (u - cx) dt / Z' V for a turn w about the
//     camera's vertical axis and an advance V along the optical axis (exact
//     for each alone). With depth, w and V are the least squares over the
//     tracks with valid depth (min_depth..max_depth, read in this frame's
//     depth image at the track's end) and |u - cx| >= min_offset_px,
//     refitted once without the tracks whose residual exceeds 3 times the
//     median one (people walking by, bad tracks). Without a depth image, or
//     with fewer than min_tracks such tracks, v is NaN and w is the median
//     over all tracks of du / (fx (1 + x^2) dt). Signs: forward positive
//     (dt the interval between the two frames' stamps); both sides flowing
//     right (du > 0) is a turn to the left, yaw_rate > 0, as the base's yaw.
//     On the simulator's frames (tests/vision/flow_sim_test.cpp) driving at
//     1 m/s gives 1.00, backing at 0.6 m/s -0.60, turning at 0.5 rad/s 0.51.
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
  int max_corners = 80;        // per side
  double quality = 0.01;       // Shi-Tomasi quality relative to the best corner
  double min_distance_px = 10.0;
  int window_px = 11;  // Lucas-Kanade window (odd)
  int pyramid_levels = 2;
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
