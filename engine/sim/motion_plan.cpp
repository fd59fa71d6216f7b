#include "engine/sim/motion_plan.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

constexpr double kCell_m = 0.01;      // arc-length step of the speed profile
constexpr double kTinyAngle = 1e-9;   // rad: no turn
constexpr double kTinyLength = 1e-9;  // m
constexpr double kSameAccel = 1e-9;   // m/s^2: cells with this accel difference merge

// A drive primitive: a line (curvature 0) or an arc.
struct Primitive {
  double length_m = 0.0;
  double curvature_1pm = 0.0;
  double v_max_mps = 0.0;
  int next_waypoint = -1;
};

class PieceBuilder {
 public:
  PieceBuilder(const Pose2& start, double t0_s) : pose_(start), t_(t0_s) {}

  void Hold(double duration_s, int next) {
    if (duration_s <= 0.0) return;
    MotionPiece p;
    p.duration_s = duration_s;
    p.next_waypoint = next;
    Push(p);
  }

  // In place, trapezoidal yaw-rate profile (triangular when the turn is short).
  void Rotate(double angle_rad, const RobotSettings& robot, int next) {
    const double turn = std::abs(angle_rad);
    if (turn < kTinyAngle) return;
    const double sign = angle_rad > 0 ? 1.0 : -1.0;
    const double w = robot.turn_rate_rps, a = robot.turn_accel_rps2;
    double t_acc = w / a, t_cruise = 0.0, peak = w;
    if (turn >= w * w / a) {
      t_cruise = (turn - w * w / a) / w;
    } else {
      t_acc = std::sqrt(turn / a);
      peak = a * t_acc;
    }
    const double target = pose_.yaw() + angle_rad;
    MotionPiece p;
    p.next_waypoint = next;
    p.duration_s = t_acc;
    p.alpha_rps2 = sign * a;
    Push(p);
    if (t_cruise > 0.0) {
      p.duration_s = t_cruise;
      p.omega0_rps = sign * peak;
      p.alpha_rps2 = 0.0;
      Push(p);
    }
    p.duration_s = t_acc;
    p.omega0_rps = sign * peak;
    p.alpha_rps2 = -sign * a;
    Push(p);
    pose_ = Pose2(pose_.x(), pose_.y(), target);  // remove rounding
  }

  // From rest through the primitives to rest: speed limits at the cell
  // nodes, then a forward pass (acceleration) and a backward pass (braking);
  // consecutive cells of one primitive with the same acceleration merge.
  void Drive(const std::vector<Primitive>& primitives, double accel) {
    std::vector<double> ds, lim{0.0};
    std::vector<int> prim_of;
    for (std::size_t k = 0; k < primitives.size(); ++k) {
      const Primitive& pr = primitives[k];
      if (pr.length_m < kTinyLength) continue;
      const int n = std::max(2, static_cast<int>(std::ceil(pr.length_m / kCell_m)));
      if (!prim_of.empty()) lim.back() = std::min(lim.back(), pr.v_max_mps);
      for (int i = 0; i < n; ++i) {
        ds.push_back(pr.length_m / n);
        prim_of.push_back(static_cast<int>(k));
        lim.push_back(pr.v_max_mps);
      }
    }
    if (ds.empty()) return;
    lim.front() = 0.0;
    lim.back() = 0.0;
    std::vector<double> v = lim;
    for (std::size_t k = 0; k + 1 < v.size(); ++k)
      v[k + 1] = std::min(v[k + 1], std::sqrt(v[k] * v[k] + 2 * accel * ds[k]));
    for (std::size_t k = ds.size(); k-- > 0;) v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2 * accel * ds[k]));

    std::size_t begin = 0;
    while (begin < ds.size()) {
      const double acc0 = (v[begin + 1] * v[begin + 1] - v[begin] * v[begin]) / (2 * ds[begin]);
      double length = ds[begin];
      std::size_t end = begin + 1;
      while (end < ds.size() && prim_of[end] == prim_of[begin]) {
        const double acc = (v[end + 1] * v[end + 1] - v[end] * v[end]) / (2 * ds[end]);
        if (std::abs(acc - acc0) > kSameAccel) break;
        length += ds[end];
        ++end;
      }
      const Primitive& pr = primitives[static_cast<std::size_t>(prim_of[begin])];
      MotionPiece p;
      p.v0_mps = v[begin];
      p.accel_mps2 = (v[end] * v[end] - v[begin] * v[begin]) / (2 * length);
      p.duration_s = 2 * length / (v[begin] + v[end]);
      p.curvature_1pm = pr.curvature_1pm;
      p.next_waypoint = pr.next_waypoint;
      Push(p);
      begin = end;
    }
  }

  void SnapTo(const Pose2& pose) { pose_ = pose; }
  std::vector<MotionPiece> Take() { return std::move(pieces_); }

 private:
  void Push(MotionPiece p) {
    p.t0_s = t_;
    p.start = pose_;
    t_ += p.duration_s;
    pose_ = EvaluatePiece(p, t_).T_world_base;
    pieces_.push_back(p);
  }

  Pose2 pose_;
  double t_;
  std::vector<MotionPiece> pieces_;
};

}  // namespace

MotionState EvaluatePiece(const MotionPiece& piece, double t_s) {
  const double tau = std::clamp(t_s - piece.t0_s, 0.0, piece.duration_s);
  const double s = piece.v0_mps * tau + 0.5 * piece.accel_mps2 * tau * tau;
  const double th0 = piece.start.yaw();
  const double k = piece.curvature_1pm;
  const double th = th0 + k * s + piece.omega0_rps * tau + 0.5 * piece.alpha_rps2 * tau * tau;
  double x = piece.start.x(), y = piece.start.y();
  if (k == 0.0) {
    x += s * std::cos(th0);
    y += s * std::sin(th0);
  } else {
    x += (std::sin(th0 + k * s) - std::sin(th0)) / k;
    y += (std::cos(th0) - std::cos(th0 + k * s)) / k;
  }
  MotionState st;
  st.T_world_base = Pose2(x, y, th);
  st.v_mps = piece.v0_mps + piece.accel_mps2 * tau;
  st.omega_rps = k * st.v_mps + piece.omega0_rps + piece.alpha_rps2 * tau;
  st.accel_mps2 = piece.accel_mps2;
  st.alpha_rps2 = k * piece.accel_mps2 + piece.alpha_rps2;
  st.next_waypoint = piece.next_waypoint;
  return st;
}

std::vector<MotionPiece> PlanLeg(const Pose2& start, double t0_s, double start_pause_s,
                                 const std::vector<LegPoint>& points, const RobotSettings& robot) {
  // Nodes: the start, then the waypoints (a waypoint on top of the previous
  // node adds its pause to it).
  std::vector<LegPoint> pts{{start.translation(), 0.0, start_pause_s, -1}};
  for (const auto& p : points) {
    if ((p.p - pts.back().p).norm() < 1e-6) {
      pts.back().pause_s += p.pause_s;
      continue;
    }
    pts.push_back(p);
  }
  PieceBuilder b(start, t0_s);
  const std::size_t n = pts.size();
  if (n == 1) {
    b.Hold(pts[0].pause_s, -1);
    return b.Take();
  }
  std::vector<double> heading(n - 1), length(n - 1), speed(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d d = pts[i + 1].p - pts[i].p;
    heading[i] = std::atan2(d.y(), d.x());
    length[i] = d.norm();
    speed[i] = pts[i + 1].speed_mps > 0.0 ? pts[i + 1].speed_mps : robot.speed_mps;
  }
  // Corners: stop-and-rotate, or an arc whose tangent points lie on the two
  // segments (each corner takes at most half of a segment).
  std::vector<double> turn(n, 0.0), tangent(n, 0.0), radius(n, 0.0);
  std::vector<bool> stop(n, false);
  for (std::size_t j = 1; j + 1 < n; ++j) {
    turn[j] = AngleDiff(heading[j], heading[j - 1]);
    const double a = std::abs(turn[j]);
    const bool turns = a > kTinyAngle;
    stop[j] = pts[j].pause_s > 0.0 || (turns && (robot.turn == "in_place" || a > robot.max_smooth_turn_rad));
    if (turns && !stop[j]) {
      const double half = std::tan(0.5 * a);
      tangent[j] = std::min({robot.turn_radius_m * half, 0.5 * length[j - 1], 0.5 * length[j]});
      radius[j] = tangent[j] / half;
    }
  }

  b.Hold(pts[0].pause_s, pts[1].index);
  b.Rotate(AngleDiff(heading[0], start.yaw()), robot, pts[1].index);
  std::vector<Primitive> run;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const std::size_t j = i + 1;
    run.push_back({length[i] - tangent[i] - (j + 1 < n ? tangent[j] : 0.0), 0.0, speed[i], pts[j].index});
    const bool last = j + 1 == n;
    if (last || stop[j]) {
      b.Drive(run, robot.max_accel_mps2);
      run.clear();
      b.SnapTo(Pose2(pts[j].p.x(), pts[j].p.y(), heading[i]));
      if (last) {
        b.Hold(pts[j].pause_s, -1);
      } else {
        b.Hold(pts[j].pause_s, pts[j + 1].index);
        b.Rotate(turn[j], robot, pts[j + 1].index);
      }
    } else if (radius[j] > 0.0) {
      const double v_arc = std::min({speed[i], speed[j], std::sqrt(robot.max_lateral_accel_mps2 * radius[j])});
      const double k = (turn[j] > 0 ? 1.0 : -1.0) / radius[j];
      run.push_back({radius[j] * std::abs(turn[j]), k, v_arc, pts[j + 1].index});
    }
  }
  return b.Take();
}

}  // namespace locstudio
