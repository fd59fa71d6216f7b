#pragma once
// Parameters of locstudio's 2-D LiDAR SLAM (slam.h), section "slam" (so
// `--set slam.loop.min_score=0.6`). Defaults, and why where no paper fixes
// them (Hess et al. 2016, "Real-time loop closure in 2D LIDAR SLAM", is
// the model; Cartographer's published defaults are quoted where we follow
// them):
//  * front_end: the LiDAR odometry's own defaults (engine/scanmatch/
//    lidar_odometry.h), so `slam.front_end.*` is `lidar_odom.*`.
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
//  * loop.search: +-3 m, +-0.5 rad. Cartographer: 7 m, 30 deg at 5 cm
//    with its branch and bound; our front end drifts much less than 3 m
//    between loops on the test logs, and the window bounds the time.
//  * loop.min_score = 0.55: Cartographer's constraint_builder.min_score;
//    our score is the mean likelihood (exp(-d^2 / 2 sigma^2)) of the
//    points at the refined pose, the same kind of [0, 1] figure.
//  * loop.cached_grids = 6: match grids of finished submaps kept (least
//    recently used dropped), each a few tens of MB at 5 cm with the window's
//    padding.
//  * local / loop sigmas 0.05 m and 0.01 rad: Cartographer weights local
//    and loop constraints alike (translation weights 1e4 and 1.1e4, i.e.
//    sigma ~0.01 m); we take 0.05 m, our point-to-line refinement's
//    typical residual, so a loop's pull distributes over the submaps.
//  * robust_loss huber, scale 2 (whitened units, i.e. 0.1 m at 0.05 m):
//    Cartographer's Huber scale 10 at weight 1e4 is also 0.1 m.
//  * optimize_every = 5 loop closures (Cartographer: every 90 nodes), and
//    once at the end; max_iterations 50.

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
  int min_points = 50;
  double min_score = 0.55;
  int cached_grids = 6;
  CorrelativeSearchParams search = {3.0, 0.5, 0.0, 0.1, 0.1};
  PoseRefineParams refine = {20, 0.1, 0.3, 0.1};

  static const FieldTable<LoopClosureParams>& Fields();
  Status Validate() const;
};

struct SlamConfig {
  LidarOdometryConfig front_end;
  LoopClosureParams loop;
  double local_sigma_xy_m = 0.05;
  double local_sigma_yaw_rad = 0.01;
  double loop_sigma_xy_m = 0.05;
  double loop_sigma_yaw_rad = 0.01;
  RobustLoss robust_loss = RobustLoss::kHuber;
  double robust_loss_scale = 2.0;
  int optimize_every = 5;
  int max_iterations = 50;
  std::string laser;  // only scans of this sensor; empty = all

  static const FieldTable<SlamConfig>& Fields();
  Status Validate() const;
};

}  // namespace locstudio
