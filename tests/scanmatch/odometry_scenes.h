#pragma once
// Worlds, paths and a driver for the LiDAR odometry tests.

#include <vector>

#include "engine/core/rng.h"
#include "engine/core/time.h"
#include "engine/scanmatch/lidar_odometry.h"
#include "engine/sensors/sensor_log.h"
#include "tests/mapping/scan_simulation.h"

namespace locstudio::testing {

struct OdometryScene {
  OccupancyGrid world;
  std::vector<Pose2> path;
  ScanSimConfig sim;
  double PathLength() const {
    double len = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) len += (path[i].translation() - path[i - 1].translation()).norm();
    return len;
  }
};

// An office-like 20 x 14 m floor: outer walls, boxes, stubs and a pillar; a
// 46 m loop through it.
inline OdometryScene OfficeScene() {
  OdometryScene s;
  s.world = MakeFreeWorld(20.0, 14.0, 0.05);
  DrawWalls(s.world, 0.5, 0.5, 19.5, 13.5, 0.1);
  FillBox(s.world, 4.0, 5.0, 6.0, 6.0);
  FillBox(s.world, 9.0, 12.0, 9.2, 13.5);
  FillBox(s.world, 13.0, 0.5, 13.2, 1.8);
  FillBox(s.world, 15.0, 7.0, 17.0, 9.0);
  FillBox(s.world, 4.0, 8.5, 5.0, 9.5);
  FillBox(s.world, 10.0, 5.0, 10.4, 5.4);
  s.path = PathThrough({{2.5, 2.5}, {17.5, 2.5}, {17.5, 11.0}, {2.5, 11.0}, {2.5, 3.0}}, 0.15, 0.1);
  s.sim.noise_sigma_m = 0.01;
  return s;
}

// Two parallel walls 2 m apart along x from 2 to 62 m, no end walls; the
// robot drives 20 m down the middle with a 10 m laser (the ends stay out
// of range).
inline OdometryScene CorridorScene() {
  OdometryScene s;
  s.world = MakeFreeWorld(64.0, 4.0, 0.05);
  FillBox(s.world, 2.0, 0.9, 62.0, 1.0);
  FillBox(s.world, 2.0, 3.0, 62.0, 3.1);
  s.path = PathThrough({{22.0, 2.0}, {42.0, 2.0}}, 0.15, 0.1);
  s.sim.max_range_m = 10.0;
  s.sim.noise_sigma_m = 0.01;
  return s;
}

// A 10 x 8 m room and a loop inside it.
inline OdometryScene RoomScene() {
  OdometryScene s;
  s.world = MakeFreeWorld(12.0, 10.0, 0.05);
  DrawWalls(s.world, 1.0, 1.0, 11.0, 9.0, 0.1);
  FillBox(s.world, 5.0, 4.0, 6.0, 5.0);
  s.path = PathThrough({{2.5, 2.5}, {9.5, 2.5}, {9.5, 7.0}, {2.5, 7.0}}, 0.15, 0.1);
  s.sim.max_range_m = 10.0;
  s.sim.noise_sigma_m = 0.01;
  return s;
}

struct OdometryNoise {
  double scale_bias = 0.0;   // fraction added to every forward motion
  double scale_sigma = 0.0;  // random fraction per step
  double lateral_sigma_m = 0.0;
  double yaw_sigma_rad = 0.0;
};

// Odometry delta from the true delta with noise.
inline Pose2 NoisyDelta(const Pose2& truth, const OdometryNoise& n, Rng& rng) {
  const double s = 1.0 + n.scale_bias + (n.scale_sigma > 0 ? rng.Gaussian(0.0, n.scale_sigma) : 0.0);
  return Pose2(truth.x() * s, truth.y() + (n.lateral_sigma_m > 0 ? rng.Gaussian(0.0, n.lateral_sigma_m) : 0.0),
               truth.yaw() + (n.yaw_sigma_rad > 0 ? rng.Gaussian(0.0, n.yaw_sigma_rad) : 0.0));
}

// The scene as a sensor log: a scan and an odometry event (noisy, integrated)
// every 0.1 s, and the truth.
inline SensorLog SceneLog(const OdometryScene& scene, const OdometryNoise& noise, std::uint64_t seed) {
  SensorLog log;
  Rng rng(seed);
  Pose2 odom = scene.path.front();
  for (std::size_t k = 0; k < scene.path.size(); ++k) {
    const Timestamp stamp = SecondsToStamp(0.1 * static_cast<double>(k));
    if (k > 0) odom = odom * NoisyDelta(scene.path[k - 1].Inverse() * scene.path[k], noise, rng);
    Odometry o;
    o.stamp = stamp;
    o.T_odom_base = odom;
    log.Add(o);
    log.Add(SimulateScan(scene.world, scene.path[k], scene.sim, &rng, stamp));
    GroundTruthPose gt;
    gt.stamp = stamp;
    gt.T_world_base = Pose3::FromPose2(scene.path[k]);
    log.Add(gt);
  }
  return log;
}

// Runs LiDAR odometry over the scene's log from the true start; odometry
// deltas from the log's odometry events unless `use_odometry` is false.
inline std::vector<ScanMatchResult> RunOdometry(const OdometryScene& scene, const SensorLog& log,
                                                const LidarOdometryConfig& config, bool use_odometry) {
  LidarOdometry lo(config);
  lo.Reset(scene.path.front());
  std::vector<ScanMatchResult> results;
  std::optional<Pose2> prev_odom, odom;
  for (const SensorEvent& e : log) {
    if (const auto* o = std::get_if<Odometry>(&e)) odom = o->T_odom_base;
    if (const auto* scan = std::get_if<LaserScan>(&e)) {
      std::optional<Pose2> delta;
      if (use_odometry && prev_odom && odom) delta = prev_odom->Inverse() * *odom;
      prev_odom = odom;
      results.push_back(lo.AddScan(*scan, delta));
    }
  }
  return results;
}

}  // namespace locstudio::testing
