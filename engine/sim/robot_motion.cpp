#include "engine/sim/robot_motion.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

std::vector<LegPoint> PointsFrom(const std::vector<Waypoint>& waypoints, int first) {
  std::vector<LegPoint> out;
  for (int i = std::max(first, 0); i < static_cast<int>(waypoints.size()); ++i) {
    const Waypoint& w = waypoints[static_cast<std::size_t>(i)];
    out.push_back({{w.x_m, w.y_m}, w.speed_mps, w.pause_s, i});
  }
  return out;
}

}  // namespace

RobotMotion RobotMotion::Plan(const Scenario& scenario) {
  const auto& wps = scenario.waypoints;
  RobotMotion m;
  // The first waypoint is the start; face the next distinct one unless told.
  const Eigen::Vector2d p0(wps.front().x_m, wps.front().y_m);
  double yaw0 = scenario.robot.start_yaw_rad;
  if (!scenario.robot.use_start_yaw) {
    yaw0 = 0.0;
    for (const auto& w : wps) {
      const Eigen::Vector2d d = Eigen::Vector2d(w.x_m, w.y_m) - p0;
      if (d.norm() >= 1e-6) {
        yaw0 = std::atan2(d.y(), d.x());
        break;
      }
    }
  }
  Leg first;
  first.start = Pose2(p0.x(), p0.y(), yaw0);
  first.pieces = PlanLeg(first.start, 0.0, wps.front().pause_s, PointsFrom(wps, 1), scenario.robot);
  m.legs_.push_back(std::move(first));

  for (const KidnapSpec& k : scenario.kidnaps) {
    KidnapEvent ev;
    ev.stamp = SecondsToStamp(k.t_s);
    const double t = StampToSeconds(ev.stamp);  // cut exactly at the reported stamp
    const MotionState before = m.LegState(m.legs_.size() - 1, t);
    ev.T_world_base_before = before.T_world_base;
    ev.T_world_base_after = k.pose;
    const int resume = k.resume >= 0 ? k.resume : before.next_waypoint;
    Leg leg;
    leg.start_s = t;
    leg.start = k.pose;
    if (resume >= 0) leg.pieces = PlanLeg(k.pose, t, 0.0, PointsFrom(wps, resume), scenario.robot);
    m.legs_.push_back(std::move(leg));
    m.kidnaps_.push_back(ev);
  }
  return m;
}

std::size_t RobotMotion::LegAt(double t_s) const {
  std::size_t k = 0;
  while (k + 1 < legs_.size() && legs_[k + 1].start_s <= t_s) ++k;
  return k;
}

MotionState RobotMotion::LegState(std::size_t k, double t_s) const {
  const Leg& leg = legs_[k];
  if (leg.pieces.empty()) {
    MotionState st;
    st.T_world_base = leg.start;
    return st;
  }
  // Last piece starting at or before t.
  auto it = std::upper_bound(leg.pieces.begin(), leg.pieces.end(), t_s,
                             [](double t, const MotionPiece& p) { return t < p.t0_s; });
  if (it != leg.pieces.begin()) --it;
  const MotionPiece& piece = *it;
  MotionState st = EvaluatePiece(piece, t_s);
  if (t_s >= piece.t0_s + piece.duration_s) {  // past the last piece: standing
    st.v_mps = st.omega_rps = st.accel_mps2 = st.alpha_rps2 = 0.0;
    if (&piece == &leg.pieces.back()) st.next_waypoint = -1;
  }
  return st;
}

MotionState RobotMotion::StateAt(double t_s) const { return LegState(LegAt(t_s), t_s); }

Pose2 RobotMotion::DrivenMotion(double t0_s, double t1_s) const {
  const std::size_t k0 = LegAt(t0_s), k1 = LegAt(t1_s);
  if (k0 == k1) return LegState(k0, t0_s).T_world_base.Inverse() * LegState(k0, t1_s).T_world_base;
  // Drive to the end of each leg, then continue from the next leg's start.
  Pose2 rel = LegState(k0, t0_s).T_world_base.Inverse() * LegState(k0, legs_[k0 + 1].start_s).T_world_base;
  for (std::size_t k = k0 + 1; k < k1; ++k) {
    rel = rel * (legs_[k].start.Inverse() * LegState(k, legs_[k + 1].start_s).T_world_base);
  }
  return rel * (legs_[k1].start.Inverse() * LegState(k1, t1_s).T_world_base);
}

double RobotMotion::PathEndTime() const {
  const Leg& leg = legs_.back();
  if (leg.pieces.empty()) return leg.start_s;
  return leg.pieces.back().t0_s + leg.pieces.back().duration_s;
}

}  // namespace locstudio
