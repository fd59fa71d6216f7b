#pragma once
// The robot's true motion over a whole scenario: the planned path through the
// waypoints, cut by kidnap events. At a kidnap the robot is lifted and put
// down at rest at the kidnap pose, then heads for the waypoint it was going
// to (or the kidnap's `resume` waypoint). The wheels (odometry) and the gyro
// never see the teleport: DrivenMotion() is the motion the robot actually
// drove between two times.

#include <vector>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/sim/motion_plan.h"
#include "engine/sim/scenario.h"

namespace locstudio {

struct KidnapEvent {
  Timestamp stamp = 0;
  Pose2 T_world_base_before;  // where the robot was lifted
  Pose2 T_world_base_after;   // where it was put down
};

class RobotMotion {
 public:
  // Plans the scenario's path and kidnaps (the scenario must be valid).
  static RobotMotion Plan(const Scenario& scenario);

  // Ground truth at t (after a kidnap: the new pose).
  MotionState StateAt(double t_s) const;
  Pose2 PoseAt(double t_s) const { return StateAt(t_s).T_world_base; }
  // T_base(t0)_base(t1) driven by the wheels, teleports left out. t0 <= t1.
  Pose2 DrivenMotion(double t0_s, double t1_s) const;

  const std::vector<KidnapEvent>& kidnaps() const { return kidnaps_; }
  // Time at which the last leg comes to its final stop.
  double PathEndTime() const;

 private:
  struct Leg {
    double start_s = 0.0;
    Pose2 start;
    std::vector<MotionPiece> pieces;
  };
  std::size_t LegAt(double t_s) const;
  // State of leg `k`'s own plan at t, also past the leg's end (before a kidnap).
  MotionState LegState(std::size_t k, double t_s) const;

  std::vector<Leg> legs_;
  std::vector<KidnapEvent> kidnaps_;
};

}  // namespace locstudio
