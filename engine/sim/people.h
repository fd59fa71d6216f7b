#pragma once
// People walking through the world: along a path (back and forth, each person
// at a random phase and a random offset across the path) or as random
// walkers that stay in free space. They occlude the LiDAR as circles.
// Positions are simulated on a fixed time step and interpolated in between.
// Each person draws from their own Rng (forked in order from the people
// seed), so adding a group does not change the people before it.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/sim/scenario.h"
#include "engine/sim/world.h"

namespace locstudio {

struct PersonTrack {
  int id = 0;     // 0, 1, ... over all groups
  int group = 0;  // index into Scenario::people
  double radius_m = 0.25;
  double step_s = 0.05;  // positions[k] is the position at k * step_s
  std::vector<Eigen::Vector2d> positions;

  Timestamp StampOf(std::size_t k) const { return SecondsToStamp(static_cast<double>(k) * step_s); }
  // Linear interpolation between the samples around t (clamped to the track).
  Eigen::Vector2d PositionAt(double t_s) const;
};

// Simulates every person over [0, duration_s].
Expected<std::vector<PersonTrack>> SimulatePeople(const std::vector<PeopleGroup>& groups, const World& world,
                                                  double duration_s, double step_s, std::uint64_t seed);

}  // namespace locstudio
