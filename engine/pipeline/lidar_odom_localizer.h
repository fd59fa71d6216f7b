#pragma once
// "lidar_odom": LiDAR odometry (engine/scanmatch/lidar_odometry.h) as a
// Localizer. It needs no map: the "map" frame is the frame of the start
// pose, and its submaps are built from the scans themselves. A global start
// (InitialPose::Global) starts at the origin of that frame.
//
// Its section "lidar_odom" holds the LidarOdometryConfig's keys
// (lidar_odom.submap.resolution, lidar_odom.search.linear_window, ...) and
// the pipeline's own: `laser` (only scans of this sensor; empty = all) and
// `odometry`, where the prediction between scans comes from:
//  * "events": the motion of the Odometry events since the previous scan,
//    T_odom_base(at previous scan)^-1 * T_odom_base(latest) (SensorLog
//    odometry is continuous raw odometry; the CARMEN reader chains it across
//    the re-anchoring ODOM lines of -corrected logs);
//  * "scan": the scans' own odometry poses (LaserScan::T_odom_base);
//  * "none": constant velocity (LidarOdometryConfig::use_constant_velocity).
// The filters' motion_source=lidar_odom embeds the same LidarOdometryConfig
// (engine/pipeline/mcl_localizers.h), with the same defaults.
// Diagnostics per scan: scan_match_score, rank_ratio, degenerate,
// update_time_ms, spread_m / spread_rad from the match covariance.

#include <memory>
#include <optional>
#include <string>

#include "engine/pipeline/localizer.h"
#include "engine/pipeline/registry.h"
#include "engine/scanmatch/lidar_odometry.h"

namespace locstudio {

enum class OdometrySource {
  kEvents,  // "events"
  kScan,    // "scan"
  kNone,    // "none"
};

struct LidarOdomPipelineConfig {
  LidarOdometryConfig lidar_odometry;  // its keys directly under the section
  OdometrySource odometry = OdometrySource::kEvents;
  std::string laser;

  static const FieldTable<LidarOdomPipelineConfig>& Fields();
  Status Validate() const { return Status::Ok(); }
};

class LidarOdomLocalizer : public Localizer {
 public:
  explicit LidarOdomLocalizer(const LidarOdomPipelineConfig& config);

  std::string Name() const override { return "lidar_odom"; }
  Status Reset(const InitialPose& initial) override;
  void Process(const SensorEvent& event) override;
  std::optional<PoseEstimate> Estimate() const override { return estimate_; }
  StepDiagnostics Diagnostics() const override { return diagnostics_; }

  const LidarOdometry& odometry() const { return odometry_; }
  const ScanMatchResult& last_result() const { return last_result_; }

 private:
  void ProcessScan(const LaserScan& scan);

  LidarOdomPipelineConfig config_;
  LidarOdometry odometry_;
  std::optional<PoseEstimate> estimate_;
  StepDiagnostics diagnostics_;
  ScanMatchResult last_result_;
  std::optional<Pose2> latest_odom_;        // last Odometry event
  std::optional<Pose2> odom_at_prev_scan_;  // odometry pose at the previous scan
};

// name "lidar_odom", needs_map = false, parameters in section "lidar_odom".
LocalizerEntry LidarOdomEntry();

}  // namespace locstudio
