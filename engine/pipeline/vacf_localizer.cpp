#include "engine/pipeline/vacf_localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "engine/core/check.h"

namespace locstudio {

namespace {

static_assert(static_cast<int>(FlowDirection::kStop) == static_cast<int>(MotionDirection::kStop) &&
                  static_cast<int>(FlowDirection::kForward) == static_cast<int>(MotionDirection::kForward) &&
                  static_cast<int>(FlowDirection::kBack) == static_cast<int>(MotionDirection::kBack) &&
                  static_cast<int>(FlowDirection::kLeft) == static_cast<int>(MotionDirection::kLeft) &&
                  static_cast<int>(FlowDirection::kRight) == static_cast<int>(MotionDirection::kRight),
              "MotionDirection mirrors FlowDirection");

constexpr auto kLoe = static_cast<std::size_t>(VacfInput::kLoe);
constexpr auto kPl = static_cast<std::size_t>(VacfInput::kPl);
constexpr auto kVoe = static_cast<std::size_t>(VacfInput::kVoe);

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The simulator's per-frame truth "3,0,1,...": empty (and no error) when
// the log has none; the simulated detector then fails at Reset.
Expected<std::vector<int>> VisiblePeopleOf(const SensorLogInfo& info) {
  std::vector<int> truth;
  const auto it = info.params.find("sim.camera.visible_people");
  if (it == info.params.end()) return truth;
  std::istringstream in(it->second);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long n = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || end == item.c_str() || *end != '\0' || n < 0) {
      return InvalidArgument("log params sim.camera.visible_people: entry " + std::to_string(truth.size() + 1) + " '" +
                             item + "' is not a count of people");
    }
    truth.push_back(static_cast<int>(n));
  }
  return truth;
}

double CameraRateOf(const SensorLogInfo& info) {
  const auto it = info.params.find("sim.camera.rate");
  if (it == info.params.end()) return 0.0;
  char* end = nullptr;
  const double rate = std::strtod(it->second.c_str(), &end);
  return end != it->second.c_str() && std::isfinite(rate) && rate > 0.0 ? rate : 0.0;
}

bool Has(const std::array<bool, kVacfInputs>& used, std::size_t i) { return used[i]; }

}  // namespace

VacfLocalizer::VacfLocalizer(const VacfPipelineConfig& config, std::unique_ptr<Localizer> loe,
                             std::unique_ptr<Localizer> pl, std::unique_ptr<Localizer> voe, std::uint64_t seed)
    : config_(config), seed_(seed), filter_(config.filter) {
  inputs_[kLoe] = std::move(loe);
  inputs_[kPl] = std::move(pl);
  inputs_[kVoe] = std::move(voe);
  for (const auto& in : inputs_) LS_CHECK(in != nullptr) << "VacfLocalizer without one of its inputs";
  pl_ = inputs_[kPl].get();
}

VacfLocalizer::~VacfLocalizer() = default;

const Localizer& VacfLocalizer::input(VacfInput which) const { return *inputs_[static_cast<std::size_t>(which)]; }

Status VacfLocalizer::SetLogInfo(const SensorLogInfo& info) {
  if (!info.has_camera) {
    return InvalidArgument(
        "vacf: the log has no camera (the consensus needs RGB-D frames for its visual "
        "odometry, optical flow and people count)");
  }
  for (auto& in : inputs_) LS_RETURN_IF_ERROR(in->SetLogInfo(info));
  LS_ASSIGN_OR_RETURN(std::vector<int> truth, VisiblePeopleOf(info));
  flow_ = std::make_unique<OpticalFlowDirection>(config_.flow, info.camera);
  counter_ = std::make_unique<PeopleCounter>(config_.people, std::move(truth), seed_ ^ 0x9e3779b97f4a7c15ULL);
  camera_rate_hz_ = CameraRateOf(info);
  return Status::Ok();
}

Status VacfLocalizer::Reset(const InitialPose& initial) {
  if (initial.global) {
    return InvalidArgument(
        "vacf: needs a known start pose (its odometry inputs start there); a global start "
        "has none");
  }
  if (flow_ == nullptr || counter_ == nullptr) {
    return InvalidArgument("vacf: no camera (SetLogInfo was not called)");
  }
  for (auto& in : inputs_) LS_RETURN_IF_ERROR(in->Reset(initial));
  LS_RETURN_IF_ERROR(counter_->Reset());
  flow_->Reset();
  filter_.Reset(initial.T_map_base, initial.stamp);
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const auto e = inputs_[i]->Estimate();
    prev_raw_[i] = e ? std::optional<Pose2>(e->T_map_base) : std::nullopt;
    step_poses_[i].reset();
  }
  frames_ = 0;
  last_odometry_.reset();
  odom_at_prev_step_.reset();
  flow_value_ = OpticalFlowValue{};
  prev_frame_.reset();
  last_frame_.reset();
  flow_for_.reset();
  people_ = PeopleCount{};
  frame_ms_ = 0.0;
  pl_reseeds_ = 0;
  reseeded_ = false;
  last_error_.clear();
  last_step_ = VacfStepResult{};
  estimate_ = PoseEstimate{initial.stamp.value_or(0), initial.T_map_base, initial.covariance, std::nullopt};
  diagnostics_ = StepDiagnostics{};
  features_ = FrameFeatures{};
  return Status::Ok();
}

void VacfLocalizer::Process(const SensorEvent& event) {
  if (const auto* frame = std::get_if<RgbdFrame>(&event)) {
    ProcessFrame(event, *frame);
  } else if (const auto* scan = std::get_if<LaserScan>(&event)) {
    ProcessScan(event, *scan);
  } else if (const auto* odom = std::get_if<Odometry>(&event)) {
    last_odometry_ = *odom;
    for (auto& in : inputs_) in->Process(event);
  } else {
    inputs_[kVoe]->Process(event);  // IMU samples (vio_ekf's gyro) and the rest
  }
}

std::size_t VacfLocalizer::FrameIndex(Timestamp stamp) {
  const std::size_t counted = frames_++;
  if (camera_rate_hz_ <= 0.0) return counted;
  const double k = std::round(StampToSeconds(stamp) * camera_rate_hz_);
  return k >= 0.0 ? static_cast<std::size_t>(k) : counted;
}

void VacfLocalizer::ProcessFrame(const SensorEvent& event, const RgbdFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  Localizer& voe = *inputs_[kVoe];
  voe.Process(event);
  const std::size_t index = FrameIndex(frame.stamp);
  features_ = FrameFeatures{};
  features_.stamp = frame.stamp;
  if (const FrameFeatures* marks = voe.LastFeatures()) features_ = *marks;
  features_.stamp = frame.stamp;
  auto rgb = frame.Rgb();
  if (!rgb.ok()) {
    last_error_ = rgb.status().message();
    frame_ms_ += MsSince(t0);
    return;
  }
  features_.width = (*rgb)->width;
  features_.height = (*rgb)->height;
  // Algorithm 1 runs on the last two frames when a step needs its value
  // (UpdateFlow): the same value as on every frame, at a third of the cost.
  auto depth = frame.Depth();
  prev_frame_ = std::move(last_frame_);
  last_frame_ = CameraFrame{frame.stamp, *rgb, depth.ok() ? *depth : nullptr};
  // Algorithm 2: the people count (one detector period late, pipelined).
  auto count = counter_->Process(frame.stamp, index, **rgb);
  if (count.ok()) {
    people_ = std::move(*count);
  } else {
    last_error_ = count.status().message();
  }
  features_.detections.clear();
  for (const PersonBox& b : people_.boxes) {
    features_.detections.push_back({b.x, b.y, b.w, b.h, static_cast<float>(b.score)});
  }
  frame_ms_ += MsSince(t0);
}

VacfStepInput VacfLocalizer::StepInput(Timestamp stamp) {
  VacfStepInput in;
  in.stamp = stamp;
  const std::optional<Pose2>& fused = filter_.pose();
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const auto e = inputs_[i]->Estimate();
    std::optional<Pose2> raw = e ? std::optional<Pose2>(e->T_map_base) : std::nullopt;
    in.poses[i] = raw;
    // Feedback odometry: an odometry-type input's increment since the
    // previous step, applied to the previous output.
    const bool odometry_type = i != kPl;
    if (config_.feedback == VacfFeedback::kOdometry && odometry_type && raw && prev_raw_[i] && fused) {
      in.poses[i] = *fused * (prev_raw_[i]->Inverse() * *raw);
    }
    prev_raw_[i] = raw;
  }
  in.people = people_.valid ? people_.count : -1;
  in.flow_valid = flow_value_.valid;
  in.flow_direction = static_cast<MotionDirection>(static_cast<int>(flow_value_.direction));
  in.flow_velocity_mps = flow_value_.velocity_mps;
  in.flow_yaw_rate_rps = flow_value_.yaw_rate_rps;
  if (last_odometry_) {
    if (odom_at_prev_step_) in.odometry_motion = odom_at_prev_step_->Inverse() * last_odometry_->T_odom_base;
    odom_at_prev_step_ = last_odometry_->T_odom_base;
  }
  step_poses_ = in.poses;
  return in;
}

void VacfLocalizer::UpdateFlow() {
  if (!last_frame_ || !prev_frame_ || flow_for_ == last_frame_->stamp) return;
  flow_for_ = last_frame_->stamp;
  // Algorithm 1 from the previous frame to the last one.
  flow_->Reset();
  auto first = flow_->Process(prev_frame_->stamp, *prev_frame_->rgb, prev_frame_->depth.get());
  auto flow = first.ok() ? flow_->Process(last_frame_->stamp, *last_frame_->rgb, last_frame_->depth.get())
                         : Expected<OpticalFlowValue>(first.status());
  if (flow.ok()) {
    flow_value_ = std::move(*flow);
  } else {
    last_error_ = flow.status().message();
  }
  features_.flow.clear();
  for (const FlowVector& f : flow_value_.vectors) features_.flow.push_back({f.u, f.v, f.du, f.dv});
}

void VacfLocalizer::ProcessScan(const SensorEvent& event, const LaserScan& scan) {
  const auto t0 = std::chrono::steady_clock::now();
  inputs_[kLoe]->Process(event);
  pl_->Process(event);
  UpdateFlow();
  // Algorithm 3 on the inputs' latest poses, people count and flow.
  last_step_ = filter_.Step(StepInput(scan.stamp));
  reseeded_ = false;
  if (last_step_.valid) {
    MaybeReseedPl(last_step_.T_map_base, scan.stamp);
    // The participants' covariances averaged as for independent inputs.
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < inputs_.size(); ++i) {
      if (!Has(last_step_.used, i)) continue;
      if (const auto e = inputs_[i]->Estimate()) cov += e->covariance;
    }
    const double n = last_step_.participants;
    estimate_ = PoseEstimate{scan.stamp, last_step_.T_map_base, cov / (n * n), std::nullopt};
  }
  FillDiagnostics(last_step_, scan.stamp, MsSince(t0) + frame_ms_);
  frame_ms_ = 0.0;
}

void VacfLocalizer::MaybeReseedPl(const Pose2& fused, Timestamp stamp) {
  if (config_.pl_reseed_distance_m <= 0.0) return;
  const auto pl = pl_->Estimate();
  if (!pl || (pl->T_map_base.translation() - fused.translation()).norm() <= config_.pl_reseed_distance_m) return;
  InitialPose at = InitialPose::At(fused, stamp);
  const double s = config_.pl_reseed_sigma_m, r = config_.pl_reseed_sigma_yaw_rad;
  at.covariance = Eigen::Vector3d(s * s, s * s, r * r).asDiagonal();
  if (!pl_->Reset(at).ok()) return;
  // The filter's odometry reference, as the runner gives one after a start.
  if (last_odometry_) pl_->Process(SensorEvent(*last_odometry_));
  prev_raw_[kPl] = fused;
  ++pl_reseeds_;
  reseeded_ = true;
}

void VacfLocalizer::FillDiagnostics(const VacfStepResult& r, Timestamp stamp, double ms) {
  const StepDiagnostics loe = inputs_[kLoe]->Diagnostics();
  const StepDiagnostics pl = pl_->Diagnostics();
  const StepDiagnostics voe = inputs_[kVoe]->Diagnostics();
  StepDiagnostics d;
  d.stamp = stamp;
  d.updated = r.valid;
  d.update_time_ms = ms;
  d.particles = pl.particles;
  d.weighed = pl.weighed;
  d.ess = pl.ess;
  d.emcl_alpha = pl.emcl_alpha;
  d.reset = pl.reset || reseeded_;
  d.scan_match_score = loe.scan_match_score;
  d.rank_ratio = loe.rank_ratio;
  d.degenerate = loe.degenerate;
  d.features = voe.features;
  d.matches = voe.matches;
  d.inliers = voe.inliers;
  d.tracking_failed = voe.tracking_failed;
  d.people = people_.valid ? people_.count : -1;
  d.consensus_mode = static_cast<int>(r.mode);
  d.flow_direction = flow_value_.valid ? static_cast<int>(flow_value_.direction) : -1;
  if (flow_value_.valid) d.flow_velocity = flow_value_.velocity_mps;
  d.flow_corrected = r.flow_corrected;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    if (step_poses_[i]) d.inputs[i] = {step_poses_[i]->x(), step_poses_[i]->y(), step_poses_[i]->yaw()};
  }
  if (estimate_) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(estimate_->covariance.topLeftCorner<2, 2>(),
                                                       Eigen::EigenvaluesOnly);
    d.spread_m = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
    d.spread_rad = std::sqrt(std::max(0.0, estimate_->covariance(2, 2)));
  }
  diagnostics_ = d;
}

}  // namespace locstudio
