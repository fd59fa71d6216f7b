#pragma once
// Parameters of locstudio's 2-D LiDAR SLAM (slam.h), section "slam" (so
// `--set slam.loop.min_score=0.6`). Defaults, and why where no paper fixes
// them (Hess et al. 2016, "Real-time loop closure in 2D LIDAR SLAM", is
// the model; Cartographer's published defaults are quoted where we follow
// them):
//  * front_end: the LiDAR odometry's defaults (engine/scanmatch/
//    lidar_odometry.h; `slam.front_end.*` is `lidar_odom.*`) except
//    submap.scans = 10: submaps are rigid in the graph, so their size bounds
//    how finely the optimization can bend the trajectory; with 90 scans
//    (~50 m of travel on intel's sparse scans) aces stays at 0.16 m ATE,
//    with 10 it reaches 0.07 m (intel 0.08 -> 0.07, freiburg-079 0.10 ->
//    0.11 m).
//  * loop.every_n_nodes = 3: a loop-closure search for every third scan;
//    the CARMEN "-corrected" logs hold sparse scans (~0.5 m apart on intel),
//    so that is a search every ~1.5 m of travel. Cartographer samples 30 %
//    of the nodes (sampling_ratio 0.3); same order.
//  * loop.max_distance = 10 m: a finished submap is searched when one of
//    its scans lies this close to the scan in the current estimate (the
//    range of a typical indoor scan); Cartographer uses 15 m to the
//    submap's origin, but our submaps span more travel.
//  * loop.min_node_gap = 50: submaps whose newest scan is fewer scans back
//    are the front end's neighbourhood, not a loop.
//  * loop.max_submaps_per_node = 3: of the submaps near a scan, only the
//    three with the nearest scans are searched; in a compact building
//    (intel) a scan is near dozens of small submaps, and three matches
//    already tie it to the old trajectory.
//  * loop.search: +-3 m, +-0.5 rad. Cartographer: 7 m, 30 deg at 5 cm
//    with its branch and bound; our front end drifts much less than 3 m
//    between loops on the test logs, and the window bounds the time.
//  * loop.min_score = 0.55: Cartographer's constraint_builder.min_score;
//    our score is the mean likelihood (exp(-d^2 / 2 sigma^2)) of the
//    points at the refined pose, the same kind of [0, 1] figure.
//  * loop.cached_grids = 3: match grids of finished submaps kept (least
//    recently used dropped). One is ~40 bytes a cell (distance, likelihood,
//    nearest obstacle, the branch-and-bound levels) over the submap plus the
//    window's padding: tens of MB at 5 cm, ~80 MB for aces' 30 m scans.
//    3 against 6: the same loop closures, aces 0.81 GB peak instead of
//    1.08 GB, intel 0.39 / 0.48 GB, freiburg-079 0.44 / 0.50 GB, no slower.
//    The finished submaps themselves are kept cut to their touched cells
//    (LogOddsGrid::Cropped, 6 bytes a cell).
//  * local / loop sigmas 0.05 m and 0.01 rad: Cartographer weights local
//    and loop constraints alike (translation weights 1e4 and 1.1e4, i.e.
//    sigma ~0.01 m); we take 0.05 m, our point-to-line refinement's
//    typical residual, so a loop's pull distributes over the submaps.
//  * robust_loss cauchy, scale 2 (whitened units, i.e. 0.1 m at 0.05 m; the
//    0.1 m of Cartographer's Huber scale 10 at weight 1e4): Huber only
//    bounds a wrong closure's pull, and on freiburg-079 a few wrong ones
//    left 1.4 m errors (ATE 0.28 m); Cauchy's pull fades with the error
//    (ATE 0.11 m, largest error 0.28 m).
//  * optimize_every = 20 loop closures (Cartographer: every 90 nodes), and
//    once at the end; max_iterations 50.
//  * loop.max_points = 120: the scan points a loop search uses, taken
//    evenly when there are more: freiburg-079's 360-beam scans search in
//    a third of the time with 120 (ATE 0.110 -> 0.107 m); intel and aces
//    (180 beams) are unchanged.

#include <string>

#include "engine/core/config.h"
#include "engine/mapping/slam/pose_graph_2d.h"
#include "engine/scanmatch/correlative_scan_matcher.h"
#include "engine/scanmatch/lidar_odometry.h"
#include "engine/scanmatch/pose_refiner.h"

namespace locstudio {

struct LoopClosureParams {
  int every_n_nodes = 3;
  double max_distance_m = 10.0;
  int min_node_gap = 50;
  int max_submaps_per_node = 3;
  int min_points = 50;
  int max_points = 120;  // 0: all
  double min_score = 0.55;
  int cached_grids = 3;
  CorrelativeSearchParams search = {3.0, 0.5, 0.0, 0.1, 0.1};
  PoseRefineParams refine = {20, 0.1, 0.3, 0.1};

  static const FieldTable<LoopClosureParams>& Fields();
  Status Validate() const;
};

struct SlamConfig {
  SlamConfig() { front_end.submap.scans = 10; }

  LidarOdometryConfig front_end;
  LoopClosureParams loop;
  double local_sigma_xy_m = 0.05;
  double local_sigma_yaw_rad = 0.01;
  double loop_sigma_xy_m = 0.05;
  double loop_sigma_yaw_rad = 0.01;
  RobustLoss robust_loss = RobustLoss::kCauchy;
  double robust_loss_scale = 2.0;
  int optimize_every = 20;
  int max_iterations = 50;
  std::string laser;  // only scans of this sensor; empty = all

  static const FieldTable<SlamConfig>& Fields();
  Status Validate() const;
};

}  // namespace locstudio
