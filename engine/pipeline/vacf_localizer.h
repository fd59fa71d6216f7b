#pragma once
// "vacf": the visually adaptive consensus filter of Kang & Lee, "Robust
// robot localization with visually adaptive consensus filters in dynamic
// corridor environments", Sec. 3 (Fig. 3), as a Localizer.
//
// It owns three inner Localizers built by the registry's factories, the
// paper's inputs (Sec. 3.1):
//  * LOE, LiDAR odometry: "lidar_odom" (section lidar_odom.*);
//  * PL, probabilistic localization: "emcl2" (default, the paper's EMCL2) or
//    "mcl", by `vacf.pl` (sections emcl2.*, mcl.*);
//  * VOE, visual odometry: "vo" (default) or "vio_ekf", by `vacf.voe`
//    (sections vo.*, vio_ekf.*; vio_ekf's inner VO is the same "vo"
//    section);
// and the camera nodes (engine/vision): OpticalFlowDirection (Algorithm 1,
// keys vacf.flow.*) and PeopleCounter (Algorithm 2, keys vacf.people.*:
// detector hog|simulated; the simulated detector's truth is the log's
// params "sim.camera.visible_people", one count per frame, engine/sim/
// simulator.cpp).
//
// Events: odometry to LOE, PL and VOE; laser scans to LOE and PL; RGB-D
// frames to VOE, the optical flow and the people counter; IMU samples and
// the rest to VOE (vio_ekf uses the gyro). The people counter gets each
// frame's index in the log: round(stamp * sim.camera.rate) where the log
// says its camera rate (the simulator's frames are at k / rate), else the
// frames counted since Reset.
//
// One step per laser scan (StepKind kLaserScan), after LOE and PL took it:
// the consensus filter (engine/fusion/vacf.h, Algorithm 3, Eqs. 5-6) on the
// inputs' latest poses (VOE's is the last frame's, at most one camera
// period old), the latest people count and the optical flow of the last
// two frames (computed then, once per step: the value a node running on
// every frame would hold, at the cost of one flow per step instead of one
// per frame).
// Choices where the paper is silent:
//  * Frames: every input starts at the run's initial pose in the map frame
//    (lidar_odom and vo take the map frame as the frame of their start
//    pose); a global start is an error (the odometry inputs would not know
//    where they are).
//  * Feedback, `vacf.feedback`:
//     - odometry (default): the odometry-type inputs (LOE, VOE) are re-based
//       on the fused pose each step: their input is the previous output
//       composed with their own increment since the previous step,
//       T_fused(k-1) * T_i(k-1)^-1 * T_i(k). Eq. 6's correction and the
//       pull toward PL then persist, and a switch of mode does not jump to
//       an odometry's own drifted frame. (The paper's Tables 5 and 7, where
//       VACF beats every input by far, are out of reach of a plain average
//       of the inputs: some such feedback is implied.)
//     - none: each input runs on its own, the consensus averages their own
//       poses.
//  * PL re-seeding, `vacf.pl_reseed_distance` (0: off): when PL's pose is
//    farther than this from the fused pose, PL is reset there
//    (InitialPose::At with pl_reseed_sigma / pl_reseed_sigma_yaw), as a
//    robot would re-initialize its MCL from a trusted pose. With feedback
//    odometry PL is the only absolute input, so the fused pose follows it
//    (about one step's motion behind when PL sticks): the gap exceeds a
//    step's motion only when PL slides off. Measured on the dynamic
//    corridor (scenario of main at 13:15, 40 s, seed 1, EMCL2 as PL; RMSE
//    at the ground-truth points, xy): EMCL2 alone 4.96 m (it slides along
//    the corridor), LOE 0.60, VOE 0.85; vacf without re-seeding 4.99, with
//    0.1 m 0.42, 0.2 m 0.45, 0.3 m 1.44, 0.5 m 1.49, 1 m 1.85. On the first
//    20 s (no slide) 0.2 m never triggers. Default 0.2 m (two steps of
//    1 m/s at 10 Hz).
// Diagnostics per step: people (-1 before the first count), consensus_mode,
// flow_direction (-1 before the first flow value), flow_velocity,
// flow_corrected, inputs[0..2] (LOE, PL, VOE as the consensus took them:
// re-based with feedback odometry), updated (the filter had an input),
// update_time_ms (the scan's LOE, PL and filter, plus the frames' VOE, flow
// and detection since the previous step), PL's particles / ess / weighed /
// emcl_alpha / reset (or a re-seed), LOE's scan_match_score / rank_ratio /
// degenerate, the VOE's last features / matches / inliers /
// tracking_failed, spread_m / spread_rad of the fused covariance
// (1/N^2 sum of the participants' covariances, as for independent inputs).
// LastFeatures(): the VOE's marks of the last frame with the last
// detection's boxes and the last frame's flow vectors. Particles(): PL's.
// Deterministic for a seed (the people counter is pipelined, never raced).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "engine/fusion/vacf.h"
#include "engine/pipeline/localizer.h"
#include "engine/pipeline/registry.h"
#include "engine/vision/optical_flow.h"
#include "engine/vision/people_detector.h"

namespace locstudio {

enum class VacfPl { kMcl, kEmcl2 };
enum class VacfVoe { kVo, kVioEkf };
enum class VacfFeedback { kNone, kOdometry };

// Section "vacf".
struct VacfPipelineConfig {
  VacfConfig filter;  // its keys directly under the section
  VacfPl pl = VacfPl::kEmcl2;
  VacfVoe voe = VacfVoe::kVo;
  VacfFeedback feedback = VacfFeedback::kOdometry;
  double pl_reseed_distance_m = 0.2;  // 0: PL is never re-seeded
  double pl_reseed_sigma_m = 0.1;
  double pl_reseed_sigma_yaw_rad = 0.05;
  PeopleCounterConfig people;  // vacf.people.*
  OpticalFlowConfig flow;      // vacf.flow.*

  static const FieldTable<VacfPipelineConfig>& Fields();
  Status Validate() const { return Status::Ok(); }
};

class VacfLocalizer : public Localizer {
 public:
  // The inner localizers must not be null; `config` validated.
  VacfLocalizer(const VacfPipelineConfig& config, std::unique_ptr<Localizer> loe, std::unique_ptr<Localizer> pl,
                std::unique_ptr<Localizer> voe, std::uint64_t seed);
  ~VacfLocalizer() override;

  std::string Name() const override { return "vacf"; }
  // Hands the log's info to the inner localizers and builds the camera
  // nodes (an error when the log has no camera).
  Status SetLogInfo(const SensorLogInfo& info) override;
  Status Reset(const InitialPose& initial) override;
  void Process(const SensorEvent& event) override;
  std::optional<PoseEstimate> Estimate() const override { return estimate_; }
  StepDiagnostics Diagnostics() const override { return diagnostics_; }
  std::vector<PoseSample> Particles() const override { return pl_->Particles(); }
  SensorKind StepKind() const override { return SensorKind::kLaserScan; }
  const FrameFeatures* LastFeatures() const override { return &features_; }

  const Localizer& input(VacfInput which) const;
  const VacfStepResult& last_step() const { return last_step_; }
  int pl_reseeds() const { return pl_reseeds_; }
  // The last error of the optical flow or the people counter on a frame
  // (empty if none): the step then goes on without it.
  const std::string& last_error() const { return last_error_; }

 private:
  void ProcessFrame(const SensorEvent& event, const RgbdFrame& frame);
  void ProcessScan(const SensorEvent& event, const LaserScan& scan);
  void UpdateFlow();
  VacfStepInput StepInput(Timestamp stamp);
  void MaybeReseedPl(const Pose2& fused, Timestamp stamp);
  void FillDiagnostics(const VacfStepResult& r, Timestamp stamp, double ms);
  std::size_t FrameIndex(Timestamp stamp);

  VacfPipelineConfig config_;
  std::uint64_t seed_;
  std::array<std::unique_ptr<Localizer>, kVacfInputs> inputs_;
  Localizer* pl_ = nullptr;
  VacfFilter filter_;
  std::unique_ptr<OpticalFlowDirection> flow_;
  std::unique_ptr<PeopleCounter> counter_;
  double camera_rate_hz_ = 0.0;  // from the log's sim.camera.rate, 0 if absent
  std::size_t frames_ = 0;

  // Per run.
  std::array<std::optional<Pose2>, kVacfInputs> prev_raw_;    // each input's own pose at the previous step
  std::array<std::optional<Pose2>, kVacfInputs> step_poses_;  // as the consensus took them
  std::optional<Odometry> last_odometry_;
  std::optional<Pose2> odom_at_prev_step_;
  struct CameraFrame {
    Timestamp stamp = 0;
    std::shared_ptr<const Image> rgb, depth;  // depth may be null
  };
  std::optional<CameraFrame> prev_frame_, last_frame_;
  std::optional<Timestamp> flow_for_;  // the last frame's stamp flow_value_ is of
  OpticalFlowValue flow_value_;
  PeopleCount people_;
  double frame_ms_ = 0.0;  // camera work since the previous step
  int pl_reseeds_ = 0;
  bool reseeded_ = false;
  std::string last_error_;
  VacfStepResult last_step_;
  std::optional<PoseEstimate> estimate_;
  StepDiagnostics diagnostics_;
  FrameFeatures features_;
};

// The registry's factories the VACF builds its inputs with. `vio_ekf` gets
// the VO factory its inner VO should come from (VioEkfEntry's argument), so
// one "vo" section serves both choices of vacf.voe.
struct VacfInputFactories {
  using Maker = std::function<std::unique_ptr<LocalizerFactory>()>;
  Maker lidar_odom;
  Maker mcl;
  Maker emcl2;
  Maker vo;
  std::function<std::unique_ptr<LocalizerFactory>(Maker make_vo)> vio_ekf;
};

// name "vacf", needs_map = true, needs_camera = true. Its factory's
// Parameters() are "vacf" (VacfPipelineConfig) followed by the inputs'
// sections: lidar_odom, mcl, emcl2, vio_ekf and vo, so `--set emcl2.*`,
// `--set vo.*` and the rest reach a run. Create validates and builds the
// inputs vacf.pl and vacf.voe select (same map and seed).
LocalizerEntry VacfEntry(VacfInputFactories factories);

}  // namespace locstudio
