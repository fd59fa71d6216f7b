#pragma once
// locstudio's 2-D LiDAR SLAM, after Cartographer (Hess et al. 2016,
// "Real-time loop closure in 2D LIDAR SLAM"):
//
//  1. Local SLAM (section IV): the LiDAR odometry of engine/scanmatch/
//     lidar_odometry.h, scan-to-submap matching predicted from the log's
//     wheel odometry (Odometry events, as the lidar_odom pipeline's
//     odometry=events), whose finished submaps it hands over. Every scan is
//     a node. Node and submap poses are both variables of the pose graph;
//     a node is tied to the submaps it was inserted into (or, when the
//     motion filter skipped it, to the one it was matched against) by its
//     pose in the submap's frame from the local trajectory (sigmas
//     local_sigma_*).
//  2. Loop closure (section V): every loop.every_n_nodes-th node is matched
//     (loop_closer.h) against each finished submap with a scan within
//     loop.max_distance of it in the current estimate, older than
//     loop.min_node_gap nodes; each accepted match is a robust edge
//     (loop_sigma_*, robust_loss).
//  3. The pose graph (pose_graph_2d.h, section IV's sparse pose adjustment)
//     is optimized every `optimize_every` loop closures and at the end,
//     with the first node fixed; nodes and submaps added after an
//     optimization are placed by the correction it gave the newest node.
//
// The trajectory starts at the first scan's odometry pose (identity
// without odometry), so the map frame is the odometry's. The map itself is
// then built from the trajectory by engine/mapping's BuildGridMap.

#include <cstddef>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/mapping/slam/slam_config.h"
#include "engine/sensors/sensor_stream.h"

namespace locstudio {

struct SlamResult {
  Trajectory trajectory;  // T_map_base of every scan used, optimized
  std::size_t scans = 0;
  std::size_t submaps = 0;
  std::size_t loop_attempts = 0;  // scan-to-submap loop searches
  std::size_t loop_closures = 0;  // accepted
  std::size_t optimizations = 0;
  double log_duration_s = 0.0;  // last minus first scan stamp
  double front_end_s = 0.0;     // processing times
  double loop_closure_s = 0.0;
  double optimization_s = 0.0;
  double total_s = 0.0;
  double final_cost = 0.0;  // of the last optimization
};

// Errors: an invalid config (naming the field), a log with no laser scan,
// the stream's read errors.
Expected<SlamResult> RunSlam(const LogSource& log, const SlamConfig& config, const ProgressFn& progress = {});

}  // namespace locstudio
