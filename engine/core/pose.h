#pragma once
// Rigid transforms in the plane (Pose2) and in space (Pose3).
//
// Conventions, written down once for the whole engine:
//  * A pose named T_a_b maps points expressed in frame b into frame a:
//    p_a = T_a_b * p_b. Composition chains frames: T_a_c = T_a_b * T_b_c.
//  * Units are metres and radians. Yaw is the counter-clockwise rotation
//    about +z, normalized to (-pi, pi].
//  * Tangent vectors order translation first, then rotation:
//    se(2) = [x, y, theta], se(3) = [vx, vy, vz, wx, wy, wz].
//  * Pose3 stores a unit quaternion (Hamilton, w last in files as in TUM:
//    qx qy qz qw) and a translation.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace locstudio {

// Wraps an angle into (-pi, pi].
double NormalizeAngle(double angle_rad);
// Smallest signed difference a - b, in (-pi, pi].
double AngleDiff(double a_rad, double b_rad);

class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x_m, double y_m, double yaw_rad);

  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }
  Eigen::Matrix2d rotation() const;

  Pose2 operator*(const Pose2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 Inverse() const;

  // exp/log of SE(2) with tangent [x, y, theta].
  static Pose2 Exp(const Eigen::Vector3d& xi);
  Eigen::Vector3d Log() const;

  // Constant-velocity interpolation on SE(2): t=0 gives a, t=1 gives b.
  static Pose2 Interpolate(const Pose2& a, const Pose2& b, double t);

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double yaw_ = 0.0;
};

class Pose3 {
 public:
  Pose3() = default;
  Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);
  static Pose3 FromMatrix(const Eigen::Matrix4d& m);
  // Planar pose lifted to 3-D (z = 0, rotation about +z).
  static Pose3 FromPose2(const Pose2& p);

  const Eigen::Quaterniond& rotation() const { return q_; }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Matrix3d rotationMatrix() const { return q_.toRotationMatrix(); }
  Eigen::Matrix4d Matrix() const;
  // Projection to the plane: x, y and the yaw of the rotated x-axis.
  Pose2 ToPose2() const;
  double Yaw() const;

  Pose3 operator*(const Pose3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const;
  Pose3 Inverse() const;

  // Rotation angle of this transform in [0, pi].
  double RotationAngle() const;

  // Interpolation on SE(3) as the TUM tools and most trackers do it:
  // translation linearly, rotation by slerp. t in [0, 1].
  static Pose3 Interpolate(const Pose3& a, const Pose3& b, double t);

 private:
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_ = Eigen::Vector3d::Zero();
};

}  // namespace locstudio
