#pragma once
// Turning waypoints into a time-parameterized motion of a differential-drive
// robot: straight lines, arcs (smooth turns) and in-place rotations, with a
// speed profile that respects the acceleration limits (forward/backward pass
// over the arc length, the usual time-optimal profile for a fixed path).
//
// The motion is a list of pieces with constant tangential acceleration and
// constant curvature (driving) or constant yaw acceleration (rotating), so
// pose, velocity and acceleration are exact at any time: the IMU reads the
// same acceleration the poses follow.

#include <Eigen/Core>
#include <vector>

#include "engine/core/pose.h"
#include "engine/sim/scenario.h"

namespace locstudio {

// Kinematic state of the base at one time.
struct MotionState {
  Pose2 T_world_base;
  double v_mps = 0.0;       // forward speed
  double omega_rps = 0.0;   // yaw rate
  double accel_mps2 = 0.0;  // dv/dt
  double alpha_rps2 = 0.0;  // d omega/dt
  int next_waypoint = -1;   // waypoint being headed for (-1: path done)

  // Acceleration of the base origin, in the base frame: (dv/dt, v * omega).
  Eigen::Vector2d BodyAcceleration() const { return {accel_mps2, v_mps * omega_rps}; }
};

struct MotionPiece {
  double t0_s = 0.0;
  double duration_s = 0.0;
  Pose2 start;
  double v0_mps = 0.0;
  double accel_mps2 = 0.0;
  double curvature_1pm = 0.0;  // yaw change per metre driven
  double omega0_rps = 0.0;     // in-place rotation
  double alpha_rps2 = 0.0;
  int next_waypoint = -1;
};

// State `t_s - piece.t0_s` into the piece (clamped to the piece).
MotionState EvaluatePiece(const MotionPiece& piece, double t_s);

// A waypoint of a leg, with its index in the scenario's list.
struct LegPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double speed_mps = 0.0;  // of the segment ending here (0: robot default)
  double pause_s = 0.0;
  int index = -1;
};

// Plans from `start` at rest at time `t0_s` through `points` to a stop at the
// last one. `start_pause_s` is spent before the first move. The last piece
// ends at rest; after it the robot stands still.
std::vector<MotionPiece> PlanLeg(const Pose2& start, double t0_s, double start_pause_s,
                                 const std::vector<LegPoint>& points, const RobotSettings& robot);

}  // namespace locstudio
