#pragma once
// A planar LiDAR in the simulated world: exact ray casting against the walls
// (or the grid), people as circles, Gaussian range noise, dropouts, and
// "no return" reported as range_max as a real driver does. A scan is taken
// at one instant (no motion distortion within the sweep).
//
// Each beam draws the same random numbers whatever it hits (one uniform for
// the dropout when dropout > 0, one Gaussian when range_sigma > 0), so
// people walking into a beam do not shift the noise of the other beams.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/rng.h"
#include "engine/sensors/sensor_types.h"
#include "engine/sim/scenario.h"
#include "engine/sim/world.h"

namespace locstudio {

struct Circle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};

class LidarSim {
 public:
  LidarSim(const LidarSettings& settings, std::uint64_t seed);

  // The scan at `stamp` with the base at T_world_base. Beam i is cast at
  // the laser's yaw plus exactly scan.AngleOf(i), the angle a reader of the
  // scan computes.
  LaserScan Scan(Timestamp stamp, const Pose2& T_world_base, const World& world, const std::vector<Circle>& people);

  const Pose2& T_base_laser() const { return T_base_laser_; }

 private:
  LidarSettings settings_;
  Rng rng_;
  Pose2 T_base_laser_;
  LaserScan prototype_;         // metadata of every scan
  std::vector<double> angles_;  // beam angles in the laser frame
};

}  // namespace locstudio
