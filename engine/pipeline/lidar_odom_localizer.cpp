#include "engine/pipeline/lidar_odom_localizer.h"

#include <chrono>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace locstudio {

namespace {

class LidarOdomFactory : public LocalizerFactory {
 public:
  std::vector<ConfigView> Parameters() override { return {Bind("lidar_odom", config_)}; }
  Status Validate() const override { return ValidateConfig(config_, "lidar_odom"); }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> /*map*/,
                                              std::uint64_t /*seed*/) override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "lidar_odom"));
    return std::unique_ptr<Localizer>(std::make_unique<LidarOdomLocalizer>(config_));
  }

 private:
  LidarOdomPipelineConfig config_;
};

}  // namespace

const FieldTable<LidarOdomPipelineConfig>& LidarOdomPipelineConfig::Fields() {
  using C = LidarOdomPipelineConfig;
  static const auto table =
      FieldTable<C>()
          .Include(&C::lidar_odometry)
          .Enum("odometry", &C::odometry,
                {{"events", OdometrySource::kEvents}, {"scan", OdometrySource::kScan}, {"none", OdometrySource::kNone}},
                "prediction source: odometry events, the scans' odometry poses, or none (constant velocity)")
          .String("laser", &C::laser, "use only scans of this sensor (empty = all)");
  return table;
}

LidarOdomLocalizer::LidarOdomLocalizer(const LidarOdomPipelineConfig& config)
    : config_(config), odometry_(config.lidar_odometry) {}

Status LidarOdomLocalizer::Reset(const InitialPose& initial) {
  const Pose2 start = initial.global ? Pose2() : initial.T_map_base;
  odometry_.Reset(start);
  estimate_ = PoseEstimate{0, start, initial.global ? Eigen::Matrix3d::Zero() : initial.covariance, std::nullopt};
  diagnostics_ = StepDiagnostics{};
  last_result_ = ScanMatchResult{};
  latest_odom_.reset();
  odom_at_prev_scan_.reset();
  return Status::Ok();
}

void LidarOdomLocalizer::Process(const SensorEvent& event) {
  if (const auto* odom = std::get_if<Odometry>(&event)) {
    latest_odom_ = odom->T_odom_base;
  } else if (const auto* scan = std::get_if<LaserScan>(&event)) {
    ProcessScan(*scan);
  }
}

void LidarOdomLocalizer::ProcessScan(const LaserScan& scan) {
  diagnostics_ = StepDiagnostics{};
  diagnostics_.stamp = scan.stamp;
  if (!config_.laser.empty() && scan.sensor != config_.laser) return;
  std::optional<Pose2> odom_now;
  switch (config_.odometry) {
    case OdometrySource::kEvents: odom_now = latest_odom_; break;
    case OdometrySource::kScan:
      if (scan.has_odom_pose) odom_now = scan.T_odom_base;
      break;
    case OdometrySource::kNone: break;
  }
  std::optional<Pose2> delta;
  if (odom_now && odom_at_prev_scan_) delta = odom_at_prev_scan_->Inverse() * *odom_now;
  if (odom_now) odom_at_prev_scan_ = odom_now;

  const auto t0 = std::chrono::steady_clock::now();
  last_result_ = odometry_.AddScan(scan, delta);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  const ScanMatchResult& r = last_result_;
  estimate_ = PoseEstimate{scan.stamp, r.T_map_base, r.covariance, std::nullopt};
  diagnostics_.updated = r.matched;
  diagnostics_.update_time_ms = ms;
  diagnostics_.scan_match_score = r.matched ? r.score : StepDiagnostics::kNaN;
  diagnostics_.rank_ratio = r.points >= 3 ? r.rank_ratio : StepDiagnostics::kNaN;
  diagnostics_.degenerate = r.degenerate;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(r.covariance.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
  diagnostics_.spread_m = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  diagnostics_.spread_rad = std::sqrt(std::max(0.0, r.covariance(2, 2)));
}

LocalizerEntry LidarOdomEntry() {
  return {"lidar_odom",
          "LiDAR odometry: correlative scan matching + least-squares refinement against local submaps "
          "(Cartographer-style local SLAM, no map needed)",
          false, [] { return std::unique_ptr<LocalizerFactory>(std::make_unique<LidarOdomFactory>()); }};
}

}  // namespace locstudio
