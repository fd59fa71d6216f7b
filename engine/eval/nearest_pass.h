#pragma once
// The nearest pass of a trajectory by a point in the plane: where and when
// the trajectory came closest to (x, y). The studio times a new ground-truth
// point with it (the stamp of the reference's nearest pass) and flags a point
// that no pass comes near.
//
// The trajectory is taken as the polyline through its positions (x, y; z
// dropped), each segment traversed at constant speed between its two stamps,
// so the closest point may lie between two poses and its stamp is
// interpolated along the segment.
//
// Several passes (a loop, a corridor driven there and back): the nearest one
// wins, the closest point over the whole trajectory; of equally near
// passes, the earliest. A segment without length (the robot standing
// still) counts at its first stamp.

#include <cstddef>

#include <Eigen/Core>

#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"

namespace locstudio {

struct NearestPass {
  Timestamp stamp = 0;      // when the trajectory was closest (interpolated along the segment)
  double distance_m = 0.0;  // from the point to the trajectory there
  Eigen::Vector2d p_world = Eigen::Vector2d::Zero();  // the closest point on the trajectory
  double yaw_rad = 0.0;     // the trajectory's pose yaw there (interpolated), not its direction of travel
  std::size_t segment = 0;  // index of the segment's first pose (0 for a one-pose trajectory)
};

// The nearest pass of `trajectory` by `p_world`; an error for an empty trajectory.
Expected<NearestPass> FindNearestPass(const Trajectory& trajectory, const Eigen::Vector2d& p_world);

}  // namespace locstudio
