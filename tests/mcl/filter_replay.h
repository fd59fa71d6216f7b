#pragma once
// Replays a simulated run through a particle filter directly (no pipeline
// adapter), so a test sees the filter's state after every update.

#include <functional>

#include "engine/mcl/particle_filter.h"
#include "tests/mcl/synthetic_world.h"

namespace locstudio::testing {

// For every scan of `run`: the odometry motion accumulated since the
// filter's last update goes into Update(); `after(scan_index, update)` is
// called after each Update().
inline void ReplayFilter(ParticleFilter& filter, const SimRun& run,
                         const std::function<void(std::size_t, const FilterUpdate&)>& after) {
  Pose2 motion, last_odom;
  bool have_odom = false;
  std::size_t scan_index = 0;
  for (const SensorEvent& e : run.log) {
    if (const auto* o = std::get_if<Odometry>(&e)) {
      if (have_odom) motion = motion * (last_odom.Inverse() * o->T_odom_base);
      last_odom = o->T_odom_base;
      have_odom = true;
    } else if (const auto* scan = std::get_if<LaserScan>(&e)) {
      const FilterUpdate u = filter.Update(motion, *scan);
      if (u.updated) motion = Pose2();
      after(scan_index++, u);
    }
  }
}

}  // namespace locstudio::testing
