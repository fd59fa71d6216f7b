#pragma once
// LiDAR odometry without a prior map, in the way the VACF paper (section 3.1,
// "LiDAR Odometry Estimation") runs Cartographer's local 2-D SLAM:
//
//  1. predict the pose from wheel odometry (or constant velocity);
//  2. correlative scan matching against the current submap around the
//     prediction (correlative_scan_matcher.h, Olson 2009), on a MatchGrid
//     rasterized from the part of the submap the scan can reach;
//  3. least-squares point-to-line refinement with an odometry prior
//     (pose_refiner.h); where the scan leaves the position unconstrained in
//     one direction (degenerate), the predicted position is kept along it;
//  4. insert the scan into the active submaps if the robot moved more than
//     submap.motion_min_distance / motion_min_angle since the last insertion
//     (Cartographer's motion filter). Two submaps are active: every scan goes
//     into both; a new one starts when the newer holds submap.scans scans,
//     and the older is then dropped, so the one matched against (the older)
//     always holds between submap.scans and 2 submap.scans scans.
//
// For SLAM (engine/mapping/slam), KeepFinishedSubmaps(true) keeps each
// dropped submap (its origin, the local pose of the first scan inserted into
// it, and its grid) for TakeFinishedSubmaps; active_submap_ids() names the
// submaps the last inserted scan went into.
//
// Each result reports the rank-deficiency measure of the VACF paper
// (section 2.1): rank_ratio, the eigenvalue ratio of the scan's point spread,
// and `degenerate` when the refinement's Hessian leaves the position
// unconstrained in one direction (hessian_ratio < degeneracy_ratio).

#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/mapping/log_odds_grid.h"
#include "engine/scanmatch/correlative_scan_matcher.h"
#include "engine/scanmatch/match_grid.h"
#include "engine/scanmatch/pose_refiner.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

// Cartographer's submaps and their motion filter (step 4).
struct SubmapParams {
  double resolution_m = 0.05;
  int scans = 90;  // Cartographer's num_range_data
  double motion_min_distance_m = 0.2;
  double motion_min_angle_rad = 0.1;
  double prob_hit = 0.55;  // Cartographer's submap defaults
  double prob_miss = 0.49;

  static const FieldTable<SubmapParams>& Fields();
  Status Validate() const { return Status::Ok(); }
};

// One table for every user of the odometry (the lidar_odom pipeline, and
// the filters' motion_source=lidar_odom under <filter>.lidar_odom), with a
// group per step: submap (1, 4), match (the grid of 2 and 3), search (2),
// refine (3).
struct LidarOdometryConfig {
  double max_range_m = 30.0;  // readings beyond are ignored for matching and cut for insertion
  SubmapParams submap;
  MatchGridParams match;  // padding_cells is set from the search window
  CorrelativeSearchParams search;
  PoseRefineParams refine;  // residual sigma: match.sigma
  // Acceptance and diagnostics.
  int min_points = 20;
  double min_score = 0.05;
  double degeneracy_ratio = 0.05;
  // In a degenerate scan, keep the predicted position along the weak
  // direction (solution remapping, Zhang, Kaess & Singh 2016).
  bool degenerate_use_prediction = true;
  bool use_constant_velocity = true;

  static const FieldTable<LidarOdometryConfig>& Fields();
  Status Validate() const;
};

struct ScanMatchResult {
  Pose2 T_map_base;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // x, y, yaw
  double score = 0.0;                                        // mean likelihood of the points at the result, [0, 1]
  int iterations = 0;
  bool converged = false;
  bool matched = false;   // false for the first scan, too few points or a score below min_score
  bool inserted = false;  // the scan went into the submaps
  int points = 0;
  double rank_ratio = 0.0;     // point spread eigenvalue ratio (VACF 2.1)
  double hessian_ratio = 0.0;  // DegeneracyRatio of the scan's Hessian
  bool degenerate = false;
};

// A submap the odometry no longer matches against (KeepFinishedSubmaps).
struct FinishedSubmap {
  std::size_t id = 0;  // 1, 2, ... in the order they were started
  Pose2 origin;        // local pose of the first scan inserted into it
  LogOddsGrid grid;    // in the odometry's local frame
  int scans = 0;
};

class LidarOdometry {
 public:
  // `config` must be valid (ValidateConfig(config, "lidar_odom")).
  explicit LidarOdometry(const LidarOdometryConfig& config);

  // Forgets the submaps; the next scan is inserted at `start`.
  void Reset(const Pose2& start);
  // odom_delta: motion of the base since the previous scan (wheel odometry,
  // T_odom_base(prev)^-1 * T_odom_base(now)), if known.
  ScanMatchResult AddScan(const LaserScan& scan, const std::optional<Pose2>& odom_delta);

  Pose2 pose() const { return pose_; }
  const LidarOdometryConfig& config() const { return config_; }
  std::size_t scans_inserted() const { return scans_inserted_; }
  std::size_t submaps_started() const { return submaps_started_; }
  // The submap scans are matched against (nullptr before the first scan).
  const LogOddsGrid* matching_submap() const { return submaps_.empty() ? nullptr : &submaps_.front().grid; }
  std::size_t matching_submap_id() const { return submaps_.empty() ? 0 : submaps_.front().id; }
  // Ids and origins (local pose of their first scan) of the active submaps, oldest first.
  std::vector<std::pair<std::size_t, Pose2>> active_submaps() const;

  // Off by default: dropped submaps are discarded.
  void KeepFinishedSubmaps(bool keep) { keep_finished_ = keep; }
  // The submaps dropped since the last call, oldest first; with `flush`
  // also the active ones (at the end of a log).
  std::vector<FinishedSubmap> TakeFinishedSubmaps(bool flush = false);

 private:
  struct Submap {
    LogOddsGrid grid;
    int scans = 0;
    std::size_t id = 0;
    Pose2 origin;
  };
  bool Insert(const LaserScan& scan, const Pose2& T_map_base);
  // Rebuilds match_grid_ when the submap changed or the scan (points_ at
  // `predicted`) reaches beyond the region it covers.
  void PrepareMatchGrid(const Pose2& predicted);
  // Correlative search + refinement of points_ around `predicted` into *r;
  // leaves *r at the prediction when the search finds nothing.
  void Match(const Pose2& predicted, ScanMatchResult* r);

  LidarOdometryConfig config_;
  LogOddsModel model_;
  MatchGridParams match_params_;  // config_.match with the padding the search needs
  Pose2 pose_;
  Pose2 last_motion_;
  bool has_motion_ = false;
  std::optional<Pose2> last_insert_;
  std::deque<Submap> submaps_;
  std::size_t scans_inserted_ = 0;
  std::size_t submaps_started_ = 0;
  bool keep_finished_ = false;
  std::vector<FinishedSubmap> finished_;
  MatchGrid match_grid_;
  std::size_t match_grid_submap_ = 0;  // id of the submap and its scan count when built
  std::size_t match_grid_scans_ = 0;
  Eigen::AlignedBox2d match_region_;
  CorrelativeScanMatcher matcher_;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> ranges_;  // scratch
};

}  // namespace locstudio
