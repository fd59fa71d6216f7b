#pragma once
// The two cameras a RenderScene is seen through, as plain math (no GL).
//
// Pixel coordinates: x to the right, y DOWN, (0, 0) the top-left corner of
// the top-left pixel; pixel (c, r) of an image (top row first) covers
// [c, c+1] x [r, r+1]. The map frame has x to the right and y up ("north").

#include <optional>

#include <Eigen/Core>

namespace locstudio {

// Top-down orthographic view: `center` (map frame, m) is the image centre.
struct View2D {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double m_per_px = 0.05;

  Eigen::Vector2d WorldToPixel(const Eigen::Vector2d& p_map, int width_px, int height_px) const;
  Eigen::Vector2d PixelToWorld(const Eigen::Vector2d& pixel, int width_px, int height_px) const;
  // Map frame (z ignored) -> clip space.
  Eigen::Matrix4d ViewProjection(int width_px, int height_px) const;
};

// Perspective camera orbiting `target`: the eye sits `distance_m` away at
// `azimuth_rad` (counter-clockwise from the map x-axis, seen from above) and
// `elevation_rad` above the ground plane; map z is up.
struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance_m = 20.0;
  double azimuth_rad = -1.9;
  double elevation_rad = 0.8;
  double fov_y_rad = 0.8;

  Eigen::Vector3d Eye() const;
  Eigen::Matrix4d ViewMatrix() const;
  Eigen::Matrix4d ViewProjection(int width_px, int height_px) const;
  // Size in metres of one pixel at the target's distance.
  double MetresPerPixelAtTarget(int height_px) const;
};

// Clip-space projection of a map-frame point to pixel coordinates; nullopt
// behind the camera.
std::optional<Eigen::Vector2d> ProjectToPixel(const Eigen::Matrix4d& view_projection, const Eigen::Vector3d& p_map,
                                              int width_px, int height_px);

}  // namespace locstudio
