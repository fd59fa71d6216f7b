#include "engine/render/view.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace locstudio {

Eigen::Vector2d View2D::WorldToPixel(const Eigen::Vector2d& p_map, int width_px, int height_px) const {
  return {(p_map.x() - center.x()) / m_per_px + 0.5 * width_px, 0.5 * height_px - (p_map.y() - center.y()) / m_per_px};
}

Eigen::Vector2d View2D::PixelToWorld(const Eigen::Vector2d& pixel, int width_px, int height_px) const {
  return {center.x() + (pixel.x() - 0.5 * width_px) * m_per_px, center.y() + (0.5 * height_px - pixel.y()) * m_per_px};
}

Eigen::Matrix4d View2D::ViewProjection(int width_px, int height_px) const {
  const double sx = 2.0 / (m_per_px * width_px);
  const double sy = 2.0 / (m_per_px * height_px);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = sx;
  m(0, 3) = -center.x() * sx;
  m(1, 1) = sy;
  m(1, 3) = -center.y() * sy;
  m(2, 2) = 0.0;  // everything on the z = 0 plane, no depth in 2-D
  return m;
}

Eigen::Vector3d OrbitCamera::Eye() const {
  const double c = std::cos(elevation_rad);
  return target +
         distance_m * Eigen::Vector3d(c * std::cos(azimuth_rad), c * std::sin(azimuth_rad), std::sin(elevation_rad));
}

Eigen::Matrix4d OrbitCamera::ViewMatrix() const {
  const Eigen::Vector3d eye = Eye();
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d up(0, 0, 1);
  if (std::abs(f.dot(up)) > 0.999) up = Eigen::Vector3d(0, 1, 0);  // looking straight down
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d OrbitCamera::ViewProjection(int width_px, int height_px) const {
  const double aspect = static_cast<double>(width_px) / std::max(1, height_px);
  const double near = std::max(1e-3, distance_m * 0.01);
  const double far = distance_m * 20.0 + 10.0;
  const double t = 1.0 / std::tan(0.5 * fov_y_rad);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = -(far + near) / (far - near);
  p(2, 3) = -2.0 * far * near / (far - near);
  p(3, 2) = -1.0;
  return p * ViewMatrix();
}

double OrbitCamera::MetresPerPixelAtTarget(int height_px) const {
  return 2.0 * distance_m * std::tan(0.5 * fov_y_rad) / std::max(1, height_px);
}

std::optional<Eigen::Vector2d> ProjectToPixel(const Eigen::Matrix4d& view_projection, const Eigen::Vector3d& p_map,
                                              int width_px, int height_px) {
  const Eigen::Vector4d c = view_projection * p_map.homogeneous();
  if (c.w() <= 1e-9) return std::nullopt;
  const double x = c.x() / c.w();
  const double y = c.y() / c.w();
  return Eigen::Vector2d((x + 1.0) * 0.5 * width_px, (1.0 - y) * 0.5 * height_px);
}

}  // namespace locstudio
