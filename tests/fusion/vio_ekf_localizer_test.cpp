// VioEkfLocalizer around a stand-in visual odometry: the filter bridges a
// stretch where the VO loses track (the RGB-TOF paper's fast-motion and
// white-wall case) with the gyro, and the entry exposes both sections.

#include "engine/pipeline/vio_ekf_localizer.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/config_io.h"
#include "engine/core/rng.h"
#include "engine/pipeline/runner.h"

namespace locstudio {
namespace {

// Circle of radius 2 m at 0.5 m/s, counter-clockwise, starting at the origin
// heading +x.
constexpr double kRadius = 2.0, kSpeed = 0.5, kOmega = kSpeed / kRadius;
Pose2 Truth(double t) {
  const double a = kOmega * t;
  return {kRadius * std::sin(a), kRadius * (1.0 - std::cos(a)), a};
}

// A VO that reports the true pose plus Gaussian noise, and loses track
// (tracking_failed, holding its last pose) inside [fail_from_s, fail_to_s).
// After the loss it either reports map poses again (a VO that relocalized)
// or, with `resumes`, carries on from the pose it held (a frame-to-frame VO:
// the motion made during the loss is missing from all its later poses).
class NoisyTruthVo : public Localizer {
 public:
  NoisyTruthVo(double fail_from_s, double fail_to_s, double sigma_m, double sigma_rad, std::uint64_t seed,
               bool resumes = false)
      : from_(fail_from_s), to_(fail_to_s), sigma_m_(sigma_m), sigma_rad_(sigma_rad), resumes_(resumes), rng_(seed) {}
  std::string Name() const override { return "noisy_truth_vo"; }
  Status Reset(const InitialPose& initial) override {
    estimate_ = PoseEstimate{0, initial.T_map_base, initial.covariance, std::nullopt};
    return Status::Ok();
  }
  void Process(const SensorEvent& event) override {
    const auto* frame = std::get_if<RgbdFrame>(&event);
    if (frame == nullptr) return;
    const double t = StampToSeconds(frame->stamp);
    const bool was_failed = diagnostics_.tracking_failed;
    diagnostics_ = StepDiagnostics{};
    diagnostics_.stamp = frame->stamp;
    diagnostics_.tracking_failed = t >= from_ && t < to_;
    diagnostics_.features = diagnostics_.tracking_failed ? 12 : 300;
    diagnostics_.inliers = diagnostics_.tracking_failed ? 0 : 120;
    if (diagnostics_.tracking_failed) return;  // holds the last pose
    if (was_failed && resumes_) drift_ = estimate_->T_map_base * Truth(t).Inverse();
    const Pose2 p = drift_ * Truth(t);
    estimate_->stamp = frame->stamp;
    estimate_->T_map_base = Pose2(p.x() + rng_.Gaussian(0, sigma_m_), p.y() + rng_.Gaussian(0, sigma_m_),
                                  p.yaw() + rng_.Gaussian(0, sigma_rad_));
  }
  std::optional<PoseEstimate> Estimate() const override { return estimate_; }
  StepDiagnostics Diagnostics() const override { return diagnostics_; }
  SensorKind StepKind() const override { return SensorKind::kRgbd; }

 private:
  double from_, to_, sigma_m_, sigma_rad_;
  bool resumes_;
  Rng rng_;
  Pose2 drift_;
  std::optional<PoseEstimate> estimate_;
  StepDiagnostics diagnostics_;
};

VioEkfPipelineConfig CircleConfig(VoAfterLoss after_loss) {
  VioEkfPipelineConfig config;
  config.vo_after_loss = after_loss;
  VioEkfConfig& f = config.filter;
  f.two_d_mode = true;
  f.vo_position_sigma_m = 0.005;
  f.vo_orientation_sigma_rad = 0.002;
  f.vo_velocity_sigma_mps = 0.08;
  f.vo_acceleration_sigma_mps2 = 1.2;
  f.imu_gyro_sigma_rps = 0.005;
  f.q_linear_velocity = 0.005;  // a smooth robot
  f.q_linear_acceleration = 0.001;
  return config;
}

// 100 Hz gyro (sigma 0.005 rad/s) and accelerometer samples along the
// circle, every 10th followed by a 10 Hz camera frame.
std::vector<SensorEvent> CircleEvents(double end_s) {
  Rng rng(11);
  std::vector<SensorEvent> events;
  for (int i = 1; i <= static_cast<int>(end_s * 100); ++i) {
    const double t = i * 0.01;
    Imu imu;
    imu.stamp = SecondsToStamp(t);
    imu.gyro_rps = Eigen::Vector3d(rng.Gaussian(0, 0.005), rng.Gaussian(0, 0.005), kOmega + rng.Gaussian(0, 0.005));
    imu.accel_mps2 = Eigen::Vector3d(0, kSpeed * kOmega, 9.80665);
    events.emplace_back(imu);
    if (i % 10 != 0) continue;
    RgbdFrame frame;
    frame.stamp = SecondsToStamp(t);
    events.emplace_back(frame);
  }
  return events;
}

constexpr double kFailFrom = 8.0, kFailTo = 12.0, kEnd = 20.0;

TEST(VioEkfLocalizerTest, KeepsPredictingWithTheGyroWhileTheVoHasLostTrack) {
  // The VO relocalizes after the loss: its poses are map poses again.
  VioEkfLocalizer loc(CircleConfig(VoAfterLoss::kAbsolute),
                      std::make_unique<NoisyTruthVo>(kFailFrom, kFailTo, 0.005, 0.002, 3));
  ASSERT_TRUE(loc.Reset(InitialPose::At(Truth(0.0), Timestamp{0})).ok());
  EXPECT_EQ(loc.StepKind(), SensorKind::kRgbd);

  double ekf_sq = 0.0, hold_sq = 0.0, ekf_end_of_window = 0.0, hold_end_of_window = 0.0;
  int frames = 0;
  for (const SensorEvent& event : CircleEvents(kEnd)) {
    loc.Process(event);
    if (!std::holds_alternative<RgbdFrame>(event)) continue;
    const double t = StampToSeconds(StampOf(event));
    const StepDiagnostics d = loc.Diagnostics();
    const bool failed = t >= kFailFrom && t < kFailTo;
    ASSERT_EQ(d.tracking_failed, failed) << t;
    EXPECT_EQ(d.features, failed ? 12 : 300);
    if (failed) {
      EXPECT_FALSE(d.updated) << t;
      EXPECT_TRUE(std::isnan(d.nis)) << t;
    } else {
      EXPECT_TRUE(d.updated) << t;
      EXPECT_TRUE(std::isfinite(d.nis)) << t;
    }
    const auto e = loc.Estimate();
    ASSERT_TRUE(e && e->T_map_base_3d);
    EXPECT_EQ(e->T_map_base_3d->translation().z(), 0.0);
    const Eigen::Vector2d truth = Truth(t).translation();
    const double ekf_err = (e->T_map_base.translation() - truth).norm();
    const double hold_err = (loc.inner().Estimate()->T_map_base.translation() - truth).norm();
    ekf_sq += ekf_err * ekf_err;
    hold_sq += hold_err * hold_err;
    if (std::abs(t - (kFailTo - 0.1)) < 1e-6) {
      ekf_end_of_window = ekf_err;
      hold_end_of_window = hold_err;
    }
    ++frames;
  }
  const double ekf_rms = std::sqrt(ekf_sq / frames), hold_rms = std::sqrt(hold_sq / frames);
  RecordProperty("ekf_rms_m", std::to_string(ekf_rms));
  RecordProperty("hold_rms_m", std::to_string(hold_rms));
  std::printf(
      "position RMS over the run: EKF %.3f m, VO holding its last pose %.3f m; at the end of the 4 s "
      "window: EKF %.3f m, holding %.3f m\n",
      ekf_rms, hold_rms, ekf_end_of_window, hold_end_of_window);
  EXPECT_GT(hold_end_of_window, 1.8);  // the chord of the 1 rad turned in the window: 1.92 m
  EXPECT_LT(ekf_rms, 0.25 * hold_rms);
  EXPECT_LT(ekf_end_of_window, 0.2 * hold_end_of_window);
}

// RMS position error over the frames after `from_s`.
double RmsAfter(VioEkfLocalizer& loc, const std::vector<SensorEvent>& events, double from_s) {
  EXPECT_TRUE(loc.Reset(InitialPose::At(Truth(0.0), Timestamp{0})).ok());
  double sq = 0.0;
  int n = 0;
  for (const SensorEvent& event : events) {
    loc.Process(event);
    const double t = StampToSeconds(StampOf(event));
    if (!std::holds_alternative<RgbdFrame>(event) || t < from_s) continue;
    sq += (loc.Estimate()->T_map_base.translation() - Truth(t).translation()).squaredNorm();
    ++n;
  }
  return std::sqrt(sq / n);
}

TEST(VioEkfLocalizerTest, ReanchoringAfterALossKeepsAResumingVoFromPullingTheFilterBack) {
  // A frame-to-frame VO carries on from the pose it held: all its later
  // poses miss the 1.9 m made during the loss.
  const std::vector<SensorEvent> events = CircleEvents(kEnd);
  VioEkfLocalizer reanchor(CircleConfig(VoAfterLoss::kReanchor),
                           std::make_unique<NoisyTruthVo>(kFailFrom, kFailTo, 0.005, 0.002, 3, true));
  VioEkfLocalizer absolute(CircleConfig(VoAfterLoss::kAbsolute),
                           std::make_unique<NoisyTruthVo>(kFailFrom, kFailTo, 0.005, 0.002, 3, true));
  const double rms_reanchor = RmsAfter(reanchor, events, kFailTo);
  const double rms_absolute = RmsAfter(absolute, events, kFailTo);
  const double rms_vo = [&] {
    double sq = 0.0;
    int n = 0;
    NoisyTruthVo vo(kFailFrom, kFailTo, 0.005, 0.002, 3, true);
    EXPECT_TRUE(vo.Reset(InitialPose::At(Truth(0.0))).ok());
    for (const SensorEvent& event : events) {
      vo.Process(event);
      const double t = StampToSeconds(StampOf(event));
      if (!std::holds_alternative<RgbdFrame>(event) || t < kFailTo) continue;
      sq += (vo.Estimate()->T_map_base.translation() - Truth(t).translation()).squaredNorm();
      ++n;
    }
    return std::sqrt(sq / n);
  }();
  std::printf("position RMS after the loss: reanchor %.3f m, absolute %.3f m, the VO alone %.3f m\n", rms_reanchor,
              rms_absolute, rms_vo);
  EXPECT_GT(rms_vo, 1.0);
  EXPECT_GT(rms_absolute, 0.5 * rms_vo);  // follows the VO back to its offset frame
  EXPECT_LT(rms_reanchor, 0.2 * rms_vo);
}

TEST(VioEkfLocalizerTest, TheRunnerKeepsOnePoseAndDiagnosticsEntryPerCameraFrame) {
  SensorLog log;
  for (SensorEvent& e : CircleEvents(4.0)) log.Add(std::move(e));
  VioEkfLocalizer loc(CircleConfig(VoAfterLoss::kReanchor), std::make_unique<NoisyTruthVo>(1.0, 2.0, 0.005, 0.002, 4));
  auto run = RunLocalizer(log, loc, InitialPose::At(Truth(0.0), Timestamp{0}));
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->trajectory.size(), 40u);
  ASSERT_EQ(run->diagnostics.size(), 40u);
  double nis_sum = 0.0;
  int nis_count = 0;
  for (const StepDiagnostics& d : run->diagnostics) {
    const double t = StampToSeconds(d.stamp);
    EXPECT_EQ(d.tracking_failed, t >= 1.0 && t < 2.0) << t;
    if (std::isfinite(d.nis)) {
      nis_sum += d.nis;
      ++nis_count;
    }
  }
  EXPECT_EQ(nis_count, 29);  // the first frame after the loss re-anchors the VO
  // 2-D mode: x y yaw vx vy ax ay measured. The VO's velocity and acceleration
  // come from the same noisy poses (errors correlated, which the filter does
  // not model), so the mean is only checked to be of the dimension's order.
  std::printf("mean VO NIS over the tracked frames: %.2f (dimension up to 7)\n", nis_sum / nis_count);
  EXPECT_GT(nis_sum / nis_count, 1.0);
  EXPECT_LT(nis_sum / nis_count, 20.0);
  const Eigen::Vector3d end = run->trajectory.poses().back().pose.translation();
  EXPECT_LT((end.head<2>() - Truth(4.0).translation()).norm(), 0.05);
}

// A stand-in VO factory with one setting in section "vo".
struct StubVoConfig {
  double sigma_m = 0.01;
  static const FieldTable<StubVoConfig>& Fields() {
    static const auto table = FieldTable<StubVoConfig>().Double("sigma", &StubVoConfig::sigma_m, "m", 0, 1, "noise");
    return table;
  }
  Status Validate() const { return Status::Ok(); }
};
class StubVoFactory : public LocalizerFactory {
 public:
  explicit StubVoFactory(double* created_sigma) : created_sigma_(created_sigma) {}
  std::vector<ConfigView> Parameters() override { return {Bind("vo", config_)}; }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid>, std::uint64_t seed) override {
    *created_sigma_ = config_.sigma_m;
    return std::unique_ptr<Localizer>(std::make_unique<NoisyTruthVo>(1e9, 1e9, config_.sigma_m, 0.0, seed));
  }

 private:
  StubVoConfig config_;
  double* created_sigma_;
};

TEST(VioEkfEntryTest, ExposesItsSectionAndTheVoSectionAndWrapsTheVo) {
  double created_sigma = -1.0;
  const LocalizerEntry entry = VioEkfEntry([&] { return std::make_unique<StubVoFactory>(&created_sigma); });
  EXPECT_EQ(entry.name, "vio_ekf");
  EXPECT_FALSE(entry.needs_map);
  EXPECT_TRUE(entry.needs_camera);
  auto factory = entry.make_factory();
  std::vector<ConfigView> params = factory->Parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[0].section(), "vio_ekf");
  EXPECT_EQ(params[1].section(), "vo");
  ASSERT_TRUE(ApplyOverride("vo.sigma=0.03", params).ok());
  ASSERT_TRUE(ApplyOverride("vio_ekf.two_d_mode=true", params).ok());
  auto loc = factory->Create(nullptr, 5);
  ASSERT_TRUE(loc.ok()) << loc.status().ToString();
  EXPECT_EQ((*loc)->Name(), "vio_ekf");
  EXPECT_DOUBLE_EQ(created_sigma, 0.03);
  EXPECT_TRUE(dynamic_cast<VioEkfLocalizer&>(**loc).filter().two_d_mode());

  params = factory->Parameters();
  ASSERT_TRUE(ApplyOverride("vio_ekf.vo_mask=1 1 1", params).ok());  // a string field takes any text ...
  auto bad = factory->Create(nullptr, 5);
  ASSERT_FALSE(bad.ok());  // ... and Create names what is wrong with it
  EXPECT_NE(bad.status().message().find("vio_ekf.vo_mask"), std::string::npos) << bad.status().message();
  EXPECT_FALSE(factory->Validate().ok());
}

TEST(VioEkfEntryTest, ParametersRoundTripThroughYaml) {
  double created_sigma = -1.0;
  auto factory = VioEkfEntry([&] { return std::make_unique<StubVoFactory>(&created_sigma); }).make_factory();
  std::vector<ConfigView> params = factory->Parameters();
  ASSERT_TRUE(ApplyOverride("vio_ekf.imu_mask=0 0 0 0 0 0 0 0 0 0 0 1 0 0 0", params).ok());
  ASSERT_TRUE(ApplyOverride("vio_ekf.vo_after_loss=absolute", params).ok());
  ASSERT_TRUE(ApplyOverride("vo.sigma=0.02", params).ok());
  const std::string yaml = ConfigToYaml(params, /*with_comments=*/true);

  auto fresh = VioEkfEntry([&] { return std::make_unique<StubVoFactory>(&created_sigma); }).make_factory();
  std::vector<ConfigView> views = fresh->Parameters();
  ASSERT_TRUE(LoadConfigYamlText(yaml, "test.yaml", views).ok()) << yaml;
  EXPECT_EQ(ConfigToYaml(views, false), ConfigToYaml(params, false));
  EXPECT_EQ(views[0].GetText(*views[0].Find("imu_mask")), "0 0 0 0 0 0 0 0 0 0 0 1 0 0 0");
  EXPECT_EQ(views[0].GetText(*views[0].Find("vo_after_loss")), "absolute");
  EXPECT_TRUE(fresh->Validate().ok());
}

TEST(VioEkfLocalizerTest, ImuRotationComesFromTheLogsExtrinsicsOrIsIdentity) {
  SensorLogInfo info;
  EXPECT_TRUE(ImuRotationOf(info).isIdentity());
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  info.extrinsics.push_back({"imu", Pose3(q, Eigen::Vector3d(0.1, 0, 0.3))});
  EXPECT_LT((ImuRotationOf(info) - q.toRotationMatrix()).norm(), 1e-12);

  // An IMU mounted with its y axis along the base's z: its y rate is the yaw rate.
  VioEkfLocalizer loc(VioEkfPipelineConfig{}, std::make_unique<NoisyTruthVo>(0, 1e9, 0, 0, 1));
  loc.SetImuRotation(ImuRotationOf(info));
  ASSERT_TRUE(loc.Reset(InitialPose::At(Pose2(), Timestamp{0})).ok());
  for (int i = 1; i <= 50; ++i) {
    Imu imu;
    imu.stamp = SecondsToStamp(0.01 * i);
    imu.gyro_rps = Eigen::Vector3d(0, 0.4, 0);
    loc.Process(imu);
  }
  EXPECT_NEAR(loc.filter().state()(VioEkf::kVYaw), 0.4, 1e-3);
  EXPECT_NEAR(loc.filter().state()(VioEkf::kVPitch), 0.0, 1e-3);
}

}  // namespace
}  // namespace locstudio
