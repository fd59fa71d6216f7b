#pragma once
// A synthetic world for the MCL tests: a 12 m x 8 m room with walls and
// pillars placed asymmetrically (so a scan has one matching pose), a robot
// driving waypoint routes, scans ray cast on the grid with seeded noise and
// odometry with known noise.

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/pose.h"
#include "engine/sensors/sensor_log.h"
#include "maps/occupancy_grid.h"

namespace locstudio::testing {

std::shared_ptr<const OccupancyGrid> MakeRoomGrid();

// Truth poses at `rate_hz` along straight legs between waypoints at
// `speed_mps`, turning in place at each waypoint (yaw_rate_rps).
std::vector<Pose2> DriveRoute(const std::vector<Eigen::Vector2d>& waypoints, double start_yaw, double speed_mps = 0.5,
                              double yaw_rate_rps = 1.0, double rate_hz = 10.0);

struct SimOptions {
  std::uint64_t seed = 1;
  double rate_hz = 10.0;
  double range_noise_m = 0.01;
  double odom_trans_noise = 0.03;  // std of the relative error of each step's translation
  double odom_rot_noise = 0.02;    // std of the rotation error per rad turned
  double odom_rot_drift = 0.005;   // std of the rotation error per m driven (rad/m)
  int beams = 271;                 // over 270 deg
  double range_max_m = 10.0;
  Pose2 T_base_laser = Pose2(0.2, 0.0, 0.0);
};

struct SimRun {
  SensorLog log;
  std::vector<Pose2> truth;          // T_map_base at each scan
  std::vector<Timestamp> stamps;     // scan stamps
  std::vector<std::size_t> kidnaps;  // indices into truth where the robot was teleported
};

// Simulates odometry + scans for `truth`. For each index in `teleports`,
// the truth jumps there without the odometry noticing (its step is zero).
SimRun Simulate(const OccupancyGrid& grid, const std::vector<Pose2>& truth, const SimOptions& options,
                const std::vector<std::size_t>& teleports = {});

// A scan at T_map_base (same model as Simulate, noise-free when rng_seed = 0).
LaserScan SimulateScan(const OccupancyGrid& grid, const Pose2& T_map_base, const SimOptions& options,
                       std::uint64_t rng_seed);

// The default route through the room (about 15 m).
std::vector<Pose2> DefaultRoute();

}  // namespace locstudio::testing
