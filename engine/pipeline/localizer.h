#pragma once
// The Localizer interface: every localization pipeline (MCL, AMCL, EMCL2,
// LiDAR odometry, and later visual ones) consumes a SensorLog's events in
// time order and keeps a pose estimate of the robot base in the map frame.

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/core/rng.h"
#include "engine/core/status.h"
#include "engine/mcl/particle_set.h"
#include "engine/reloc/reloc_attempt.h"
#include "engine/sensors/sensor_log.h"
#include "maps/hybrid_map.h"

namespace locstudio {

// How a run starts: at a known pose (with uncertainty) or lost (global
// localization, e.g. particles uniform over free space).
struct InitialPose {
  bool global = false;
  Pose2 T_map_base;
  Eigen::Matrix3d covariance = Eigen::Vector3d(0.25 * 0.25, 0.25 * 0.25, 0.1 * 0.1).asDiagonal();
  // When the pose holds (e.g. the first ground-truth pose's stamp). The
  // runner then skips the scans before it and hands the localizer only the
  // last odometry reading before it, so the motion the robot made before
  // that time is not applied on top of the pose. Unset: the log's start.
  std::optional<Timestamp> stamp;

  static InitialPose At(const Pose2& pose, std::optional<Timestamp> at = std::nullopt) {
    return {false, pose, InitialPose{}.covariance, at};
  }
  static InitialPose Global() { return {true, {}, InitialPose{}.covariance, std::nullopt}; }
};

struct PoseEstimate {
  Timestamp stamp = 0;
  Pose2 T_map_base;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // x, y, yaw
  // The full 6-DoF pose where the localizer estimates one (visual odometry,
  // the VO+IMU EKF); T_map_base is its planar projection.
  std::optional<Pose3> T_map_base_3d;
};

// Health signals of the last processed event, for the studio's timeline and
// the diagnostics CSV. NaN / -1 = not applicable to this localizer.
struct StepDiagnostics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Timestamp stamp = 0;
  bool updated = false;  // a measurement update ran on this event
  double update_time_ms = kNaN;
  int particles = -1;        // kept after the update (AMCL's KLD resampling may shrink the set)
  int weighed = -1;          // particles weighed by the update, the set `ess` is over (ess <= weighed)
  double ess = kNaN;         // effective sample size of the weighed set, before resampling
  double spread_m = kNaN;    // sqrt of the position covariance's largest eigenvalue
  double spread_rad = kNaN;  // heading standard deviation
  double emcl_alpha = kNaN;  // EMCL2 non-penetration / likelihood ratio
  double scan_match_score = kNaN;
  double rank_ratio = kNaN;  // smallest/largest eigenvalue of the scan's point spread (VACF 2.1)
  bool reset = false;        // random injection, expansion or sensor reset happened
  bool degenerate = false;   // e.g. corridor scan flagged rank-deficient
  // Visual odometry and the VO+IMU EKF (RGB-TOF paper, Sec. 3-4).
  int features = -1;             // keypoints with valid depth in the frame
  int matches = -1;              // descriptor matches against the local map
  int inliers = -1;              // RANSAC PnP inliers
  int ransac_iterations = -1;    // N_ran of Eq. (9) used for this frame
  double nis = kNaN;             // normalized innovation squared of the EKF's last update
  bool tracking_failed = false;  // the step's motion is unknown (VO lost: too few features, matches or inliers)
  // The visually adaptive consensus filter (Kang & Lee, "Robust robot
  // localization with visually adaptive consensus filters in dynamic
  // corridor environments", Sec. 3.2-3.3).
  int people = -1;              // people counted in view (Algorithm 2) at the step
  int consensus_mode = -1;      // Algorithm 3's branch: 0 LiDAR (LOE, PL), 1 all (LOE, PL, VOE), 2 visual (VOE)
  int flow_direction = -1;      // Algorithm 1: 0 stop, 1 forward, 2 back, 3 left, 4 right (FlowDirection)
  double flow_velocity = kNaN;  // v of Eq. (6) from the optical flow, m/s (forward positive)
  bool flow_corrected = false;  // Eq. (6)'s v/L term was applied at this step
  // The consensus inputs' poses at the step, in the map frame: LOE, PL, VOE
  // (NaN where an input has none yet or the pipeline is not VACF).
  struct InputPose {
    double x = kNaN, y = kNaN, yaw = kNaN;
  };
  std::array<InputPose, 3> inputs{};
  // Filled in after the run by the lost-track detector (lost_track.h).
  double map_agreement = kNaN;  // share of the scan's endpoints near a mapped obstacle at the estimate
  bool lost = false;            // inside a reported lost stretch
};

// What a visual localizer saw in one frame, for the studio's camera dock:
// each keypoint at (u, v) in the colour image; a matched one also at
// (ref_u, ref_v) in the reference (key)frame it was matched to.
struct FeatureMark {
  enum class State : std::uint8_t { kDetected, kMatched, kInlier };
  float u = 0.0f;
  float v = 0.0f;
  float ref_u = std::numeric_limits<float>::quiet_NaN();
  float ref_v = std::numeric_limits<float>::quiet_NaN();
  State state = State::kDetected;
};

// A person the detector found (Algorithm 2 of the VACF paper), a box in
// the colour image's pixels.
struct DetectionMark {
  float x = 0.0f, y = 0.0f, w = 0.0f, h = 0.0f;
  float score = 0.0f;
};

// One optical-flow track (Algorithm 1 of the VACF paper): the corner at
// (u, v) moved by (du, dv) px since the previous frame.
struct FlowMark {
  float u = 0.0f, v = 0.0f, du = 0.0f, dv = 0.0f;
};

struct FrameFeatures {
  Timestamp stamp = 0;
  int width = 0;  // of the image the marks are in
  int height = 0;
  std::vector<FeatureMark> marks;
  std::vector<DetectionMark> detections;  // the last people detection's boxes (VACF)
  std::vector<FlowMark> flow;             // the frame's optical-flow tracks (VACF)
};

class Localizer {
 public:
  virtual ~Localizer() = default;

  virtual std::string Name() const = 0;
  // What the log says about itself (camera intrinsics, extrinsics), before
  // Reset: the runner hands it the stream's info. An error (e.g. the log has
  // no camera the localizer needs) stops the run. Default: not needed.
  virtual Status SetLogInfo(const SensorLogInfo& /*info*/) { return Status::Ok(); }
  // The hybrid map of the run, when the map is one (an .lsmap, or a map
  // with a keyframe library from a mapping tour), before Reset: its
  // keyframe library is what relocalization retrieves from. An error stops
  // the run. Default: not needed.
  virtual Status SetHybridMap(std::shared_ptr<const HybridMap> /*map*/) { return Status::Ok(); }
  virtual Status Reset(const InitialPose& initial) = 0;
  // Consumes one event (laser scans and odometry; others may be ignored).
  virtual void Process(const SensorEvent& event) = 0;
  // Current estimate; nullopt before the first one exists.
  virtual std::optional<PoseEstimate> Estimate() const = 0;
  virtual StepDiagnostics Diagnostics() const = 0;
  // A second observation's likelihood for the next measurement update of a
  // particle filter that fuses one (ParticleFilter::SetObservationLikelihood);
  // ignored by the others.
  virtual void SetObservationLikelihood(std::function<double(const Pose2&)> /*likelihood*/) {}
  // Where a particle filter that injects random particles draws them
  // (ParticleFilter::SetInjectionProposal); ignored by the others.
  virtual void SetInjectionProposal(std::function<std::optional<Pose2>(Rng&)> /*proposal*/) {}
  // Current particle set (empty for non-particle localizers).
  virtual std::vector<PoseSample> Particles() const { return {}; }
  // The kind of event that is one step of this localizer: the runner keeps
  // a pose and a diagnostics entry after each (laser scans for the LiDAR
  // pipelines, RGB-D frames for the visual ones).
  virtual SensorKind StepKind() const { return SensorKind::kLaserScan; }
  // The features of the last step's frame; null for non-visual localizers.
  virtual const FrameFeatures* LastFeatures() const { return nullptr; }
  // The relocalization attempts of the run so far, in order (the explainer's
  // data); null for localizers that do not relocalize.
  virtual const std::vector<RelocAttempt>* RelocAttempts() const { return nullptr; }
};

}  // namespace locstudio
