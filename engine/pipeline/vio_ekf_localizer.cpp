#include "engine/pipeline/vio_ekf_localizer.h"

#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "engine/core/check.h"

namespace locstudio {

namespace {

constexpr double kGravityMps2 = 9.80665;

double SecondsBetween(Timestamp a, Timestamp b) { return static_cast<double>(b - a) * 1e-9; }

// The body-frame linear velocity of the constant twist that moves the base
// by T_prev_cur in dt: the translation part of log(T_prev_cur) / dt,
// V(phi)^-1 t with V^-1 = I - [phi]x / 2 + (1 - a / b) / theta^2 [phi]x^2,
// a = theta sin(theta), b = 2 (1 - cos(theta)). Unlike the chord t / dt it
// has no sideways component on a circle, as the process model expects.
Eigen::Vector3d TwistVelocity(const Pose3& T_prev_cur, double dt) {
  const Eigen::AngleAxisd aa(T_prev_cur.rotation());
  const Eigen::Vector3d phi = aa.axis() * aa.angle();
  const double theta = aa.angle();
  Eigen::Matrix3d W;
  W << 0, -phi.z(), phi.y(), phi.z(), 0, -phi.x(), -phi.y(), phi.x(), 0;
  Eigen::Matrix3d V_inv = Eigen::Matrix3d::Identity() - 0.5 * W;
  if (theta > 1e-6) {
    V_inv += (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / (theta * theta) * W * W;
  } else {
    V_inv += W * W / 12.0;
  }
  return V_inv * T_prev_cur.translation() / dt;
}

StateMask MaskOrDie(const std::string& text, const std::string& what) {
  auto mask = ParseStateMask(text, what);
  LS_CHECK(mask.ok()) << "VioEkfLocalizer with an unvalidated config: " << mask.status().ToString();
  return *mask;
}

class VioEkfFactory : public LocalizerFactory {
 public:
  explicit VioEkfFactory(std::unique_ptr<LocalizerFactory> vo) : vo_(std::move(vo)) {}

  std::vector<ConfigView> Parameters() override {
    std::vector<ConfigView> views{Bind("vio_ekf", config_)};
    for (ConfigView& v : vo_->Parameters()) views.push_back(std::move(v));
    return views;
  }
  Status Validate() const override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "vio_ekf"));
    return vo_->Validate();
  }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "vio_ekf"));
    LS_ASSIGN_OR_RETURN(auto inner, vo_->Create(std::move(map), seed));
    return std::unique_ptr<Localizer>(std::make_unique<VioEkfLocalizer>(config_, std::move(inner)));
  }

 private:
  VioEkfPipelineConfig config_;
  std::unique_ptr<LocalizerFactory> vo_;
};

}  // namespace

const FieldTable<VioEkfPipelineConfig>& VioEkfPipelineConfig::Fields() {
  using C = VioEkfPipelineConfig;
  static const auto table =
      FieldTable<C>()
          .Include(&C::filter)
          .Enum("vo_after_loss", &C::vo_after_loss,
                {{"reanchor", VoAfterLoss::kReanchor}, {"absolute", VoAfterLoss::kAbsolute}},
                "VO poses after a loss: tied to the filter's pose at the first tracked frame (reanchor), or taken "
                "as map poses (absolute, a relocalizing VO)");
  return table;
}

VioEkfLocalizer::VioEkfLocalizer(const VioEkfPipelineConfig& config, std::unique_ptr<Localizer> inner_vo)
    : config_(config),
      inner_(std::move(inner_vo)),
      filter_(ProcessNoiseOf(config.filter), config.filter.two_d_mode, config.filter.acceleration_time_constant_s),
      vo_mask_(MaskOrDie(config.filter.vo_mask, "vio_ekf.vo_mask")),
      imu_mask_(MaskOrDie(config.filter.imu_mask, "vio_ekf.imu_mask")),
      vo_R_(VoCovarianceOf(config.filter)),
      imu_R_(ImuCovarianceOf(config.filter)) {
  LS_CHECK(inner_ != nullptr) << "VioEkfLocalizer without an inner visual odometry";
}

Status VioEkfLocalizer::SetLogInfo(const SensorLogInfo& info) {
  R_base_imu_ = ImuRotationOf(info);
  return inner_->SetLogInfo(info);
}

Status VioEkfLocalizer::Reset(const InitialPose& initial) {
  LS_RETURN_IF_ERROR(inner_->Reset(initial));
  // Eq. 30: the start pose (the origin on a global start, as lidar_odom)
  // with zero velocities; P_0 from the config, x, y, yaw from `initial`.
  VioEkf::State x0 = VioEkf::State::Zero();
  VioEkf::Covariance P0 = InitialCovarianceOf(config_.filter);
  if (!initial.global) {
    x0(VioEkf::kX) = initial.T_map_base.x();
    x0(VioEkf::kY) = initial.T_map_base.y();
    x0(VioEkf::kYaw) = initial.T_map_base.yaw();
    const int planar[3] = {VioEkf::kX, VioEkf::kY, VioEkf::kYaw};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) P0(planar[r], planar[c]) = initial.covariance(r, c);
    }
  }
  filter_.Reset(x0, P0);
  filter_stamp_ = initial.stamp;
  prev_vo_.reset();
  T_map_vo_ = Pose3();  // the VO starts at the same pose
  vo_lost_ = false;
  rejected_ = 0;
  diagnostics_ = StepDiagnostics{};
  estimate_.reset();
  PublishEstimate(initial.stamp.value_or(0));
  return Status::Ok();
}

void VioEkfLocalizer::Process(const SensorEvent& event) {
  if (const auto* frame = std::get_if<RgbdFrame>(&event)) {
    ProcessFrame(event, frame->stamp);
  } else if (const auto* imu = std::get_if<Imu>(&event)) {
    ProcessImu(*imu);
  } else {
    inner_->Process(event);
  }
}

void VioEkfLocalizer::PredictTo(Timestamp stamp) {
  if (filter_stamp_ && stamp > *filter_stamp_) filter_.Predict(SecondsBetween(*filter_stamp_, stamp));
  if (!filter_stamp_ || stamp > *filter_stamp_) filter_stamp_ = stamp;
}

void VioEkfLocalizer::ProcessFrame(const SensorEvent& event, Timestamp stamp) {
  const auto t0 = std::chrono::steady_clock::now();
  inner_->Process(event);
  const StepDiagnostics vo = inner_->Diagnostics();
  const std::optional<PoseEstimate> vo_pose = inner_->Estimate();

  diagnostics_ = StepDiagnostics{};
  diagnostics_.stamp = stamp;
  diagnostics_.features = vo.features;
  diagnostics_.matches = vo.matches;
  diagnostics_.inliers = vo.inliers;
  diagnostics_.ransac_iterations = vo.ransac_iterations;
  diagnostics_.tracking_failed = vo.tracking_failed;

  PredictTo(stamp);
  if (!vo.tracking_failed && vo_pose) {
    const Pose3 T_vo_base = vo_pose->T_map_base_3d.value_or(Pose3::FromPose2(vo_pose->T_map_base));
    if (vo_lost_ && config_.vo_after_loss == VoAfterLoss::kReanchor) T_map_vo_ = FilterPose() * T_vo_base.Inverse();
    VoSample sample{stamp, T_map_vo_ * T_vo_base, std::nullopt};
    if (!vo_lost_ || config_.vo_after_loss == VoAfterLoss::kAbsolute) {
      const EkfUpdateResult r = UpdateWithVo(sample);
      diagnostics_.updated = r.applied;
      if (r.applied) diagnostics_.nis = r.nis;
      if (r.rejected) {
        // An outlier: the VO's pose disagrees with the filter beyond the
        // gate. Its next tracked pose is re-anchored as after a loss.
        ++rejected_;
        prev_vo_.reset();
        vo_lost_ = true;
        PublishEstimate(stamp);
        diagnostics_.update_time_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return;
      }
    }
    prev_vo_ = sample;
    vo_lost_ = false;
  } else {
    prev_vo_.reset();  // the next velocity needs two tracked frames in a row
    vo_lost_ = true;
  }
  PublishEstimate(stamp);
  diagnostics_.update_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

EkfUpdateResult VioEkfLocalizer::UpdateWithVo(VoSample& sample) {
  VioEkf::State z = VioEkf::State::Zero();
  StateMask mask = vo_mask_;
  z.segment<3>(VioEkf::kX) = sample.T_map_base.translation();
  z.segment<3>(VioEkf::kRoll) = RpyOf(sample.T_map_base.rotationMatrix());
  const double dt = prev_vo_ ? SecondsBetween(prev_vo_->stamp, sample.stamp) : 0.0;
  if (prev_vo_ && dt > 0.0) {
    sample.velocity_base = TwistVelocity(prev_vo_->T_map_base.Inverse() * sample.T_map_base, dt);
    z.segment<3>(VioEkf::kVx) = *sample.velocity_base;
  }
  if (sample.velocity_base && prev_vo_->velocity_base) {
    z.segment<3>(VioEkf::kAx) = (*sample.velocity_base - *prev_vo_->velocity_base) / dt;
  }
  // The VO gives no angular rates; velocity and acceleration only when derived.
  for (int i = VioEkf::kVRoll; i <= VioEkf::kVYaw; ++i) mask[static_cast<std::size_t>(i)] = false;
  for (int i = 0; i < 3; ++i) {
    if (!sample.velocity_base) mask[static_cast<std::size_t>(VioEkf::kVx + i)] = false;
    if (!sample.velocity_base || !prev_vo_->velocity_base) mask[static_cast<std::size_t>(VioEkf::kAx + i)] = false;
  }
  return filter_.Update(z, mask, vo_R_, config_.filter.vo_gate_probability);
}

void VioEkfLocalizer::ProcessImu(const Imu& imu) {
  PredictTo(imu.stamp);
  VioEkf::State z = VioEkf::State::Zero();
  StateMask mask = imu_mask_;
  z.segment<3>(VioEkf::kVRoll) = R_base_imu_ * imu.gyro_rps;
  // Specific force f = a - R^T g: a = f + R^T g, g = (0, 0, -9.81) in the map.
  const VioEkf::State& x = filter_.state();
  const Eigen::Matrix3d R = RotationOfRpy(x(VioEkf::kRoll), x(VioEkf::kPitch), x(VioEkf::kYaw));
  z.segment<3>(VioEkf::kAx) = R_base_imu_ * imu.accel_mps2 + R.transpose() * Eigen::Vector3d(0, 0, -kGravityMps2);
  if (!imu.has_gyro) {
    for (int i = VioEkf::kVRoll; i <= VioEkf::kVYaw; ++i) mask[static_cast<std::size_t>(i)] = false;
  }
  filter_.Update(z, mask, imu_R_);
  PublishEstimate(imu.stamp);
}

Pose3 VioEkfLocalizer::FilterPose() const {
  const VioEkf::State& x = filter_.state();
  const Eigen::Quaterniond q(RotationOfRpy(x(VioEkf::kRoll), x(VioEkf::kPitch), x(VioEkf::kYaw)));
  return Pose3(q.normalized(), x.segment<3>(VioEkf::kX));
}

void VioEkfLocalizer::PublishEstimate(Timestamp stamp) {
  const VioEkf::State& x = filter_.state();
  const VioEkf::Covariance& P = filter_.covariance();
  PoseEstimate e;
  e.stamp = stamp;
  e.T_map_base = Pose2(x(VioEkf::kX), x(VioEkf::kY), x(VioEkf::kYaw));
  e.T_map_base_3d = FilterPose();
  const int planar[3] = {VioEkf::kX, VioEkf::kY, VioEkf::kYaw};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) e.covariance(r, c) = P(planar[r], planar[c]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(e.covariance.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
  diagnostics_.spread_m = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  diagnostics_.spread_rad = std::sqrt(std::max(0.0, e.covariance(2, 2)));
  estimate_ = e;
}

Eigen::Matrix3d ImuRotationOf(const SensorLogInfo& info, const std::string& imu_sensor) {
  for (const Extrinsics& e : info.extrinsics) {
    if (e.sensor == imu_sensor) return e.T_base_sensor.rotationMatrix();
  }
  return Eigen::Matrix3d::Identity();
}

LocalizerEntry VioEkfEntry(std::function<std::unique_ptr<LocalizerFactory>()> make_vo_factory) {
  LocalizerEntry entry{"vio_ekf",
                       "visual odometry fused with the IMU's gyro by a 15-state EKF (RGB-TOF paper, Sec. 4): the "
                       "filter keeps predicting where the VO loses track",
                       false,
                       [make_vo_factory = std::move(make_vo_factory)] {
                         return std::unique_ptr<LocalizerFactory>(std::make_unique<VioEkfFactory>(make_vo_factory()));
                       },
                       true};
  return entry;
}

}  // namespace locstudio
