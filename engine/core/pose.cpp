#include "engine/core/pose.h"

#include <cmath>
#include <limits>

namespace locstudio {

double NormalizeAngle(double a) {
  if (a > -M_PI && a <= M_PI) return a;  // what remainder() returns for these, without its cost
  a = std::remainder(a, 2.0 * M_PI);     // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

double AngleDiff(double a, double b) { return NormalizeAngle(a - b); }

Pose2::Pose2(double x_m, double y_m, double yaw_rad) : x_(x_m), y_(y_m), yaw_(NormalizeAngle(yaw_rad)) {}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  return {x_ + c * o.x_ - s * o.y_, y_ + s * o.x_ + c * o.y_, yaw_ + o.yaw_};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  return {x_ + c * p.x() - s * p.y(), y_ + s * p.x() + c * p.y()};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  return {-(c * x_ + s * y_), -(-s * x_ + c * y_), -yaw_};
}

Pose2 Pose2::Exp(const Eigen::Vector3d& xi) {
  const double th = xi.z();
  double a, b;  // V = [[a, -b], [b, a]]
  if (std::abs(th) < 1e-9) {
    a = 1.0 - th * th / 6.0;
    b = th / 2.0;
  } else {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th;
  }
  return {a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y(), th};
}

Eigen::Vector3d Pose2::Log() const {
  const double th = yaw_;
  double a, b;
  if (std::abs(th) < 1e-9) {
    a = 1.0 - th * th / 6.0;
    b = th / 2.0;
  } else {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th;
  }
  const double det = a * a + b * b;  // inverse of [[a,-b],[b,a]]
  return {(a * x_ + b * y_) / det, (-b * x_ + a * y_) / det, th};
}

Pose2 Pose2::Interpolate(const Pose2& a, const Pose2& b, double t) { return a * Exp(t * (a.Inverse() * b).Log()); }

Pose3::Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation) : q_(rotation), t_(translation) {
  // Normalize only what is not already unit length, so a quaternion read
  // back from a file keeps its exact bits.
  if (std::abs(q_.squaredNorm() - 1.0) > 8.0 * std::numeric_limits<double>::epsilon()) q_.normalize();
}

Pose3 Pose3::FromMatrix(const Eigen::Matrix4d& m) {
  return {Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())), m.topRightCorner<3, 1>()};
}

Pose3 Pose3::FromPose2(const Pose2& p) {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(p.yaw(), Eigen::Vector3d::UnitZ())), Eigen::Vector3d(p.x(), p.y(), 0.0)};
}

Eigen::Matrix4d Pose3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q_.toRotationMatrix();
  m.topRightCorner<3, 1>() = t_;
  return m;
}

double Pose3::Yaw() const {
  const Eigen::Vector3d x_axis = q_ * Eigen::Vector3d::UnitX();
  return std::atan2(x_axis.y(), x_axis.x());
}

Pose2 Pose3::ToPose2() const { return {t_.x(), t_.y(), Yaw()}; }

Pose3 Pose3::operator*(const Pose3& o) const { return {q_ * o.q_, t_ + q_ * o.t_}; }

Eigen::Vector3d Pose3::operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

Pose3 Pose3::Inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return {qi, -(qi * t_)};
}

double Pose3::RotationAngle() const {
  // Same formula as the TUM tools: acos((trace(R) - 1) / 2), clamped.
  const double c = (q_.toRotationMatrix().trace() - 1.0) / 2.0;
  return std::acos(std::min(1.0, std::max(-1.0, c)));
}

Pose3 Pose3::Interpolate(const Pose3& a, const Pose3& b, double t) {
  return {a.q_.slerp(t, b.q_), a.t_ + t * (b.t_ - a.t_)};
}

}  // namespace locstudio
