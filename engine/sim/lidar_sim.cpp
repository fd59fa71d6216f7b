#include "engine/sim/lidar_sim.h"

#include <cmath>

namespace locstudio {

LidarSim::LidarSim(const LidarSettings& settings, std::uint64_t seed)
    : settings_(settings), rng_(seed), T_base_laser_(settings.x_m, settings.y_m, settings.yaw_rad) {
  const bool full_circle = settings.fov_rad >= 2 * M_PI - 1e-9;
  const double increment = settings.fov_rad / (full_circle ? settings.beams : settings.beams - 1);
  prototype_.sensor = settings.sensor;
  prototype_.angle_min_rad = static_cast<float>(-0.5 * settings.fov_rad);
  prototype_.angle_increment_rad = static_cast<float>(increment);
  prototype_.range_min_m = static_cast<float>(settings.range_min_m);
  prototype_.range_max_m = static_cast<float>(settings.range_max_m);
  prototype_.T_base_laser = T_base_laser_;
  angles_.resize(static_cast<std::size_t>(settings.beams));
  for (std::size_t i = 0; i < angles_.size(); ++i) angles_[i] = static_cast<double>(prototype_.AngleOf(i));
}

LaserScan LidarSim::Scan(Timestamp stamp, const Pose2& T_world_base, const World& world,
                         const std::vector<Circle>& people) {
  LaserScan scan = prototype_;
  scan.stamp = stamp;
  scan.ranges_m.resize(angles_.size());
  const Pose2 T_world_laser = T_world_base * T_base_laser_;
  const Eigen::Vector2d o = T_world_laser.translation();
  const double range_max = settings_.range_max_m;
  const float no_return = prototype_.range_max_m;
  for (std::size_t i = 0; i < angles_.size(); ++i) {
    const double angle = T_world_laser.yaw() + angles_[i];
    double r = world.CastRay(o, angle, range_max);
    if (!people.empty()) {
      const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
      for (const Circle& c : people) {
        const double t = RayCircleDistance(o, u, c.center, c.radius_m);
        if (t >= 0.0 && t < r) r = t;
      }
    }
    bool valid = r < range_max;
    if (settings_.dropout_probability > 0.0 && rng_.Uniform() < settings_.dropout_probability) valid = false;
    if (settings_.range_sigma_m > 0.0) r += rng_.Gaussian(0.0, settings_.range_sigma_m);
    valid = valid && r >= settings_.range_min_m && r < range_max;
    scan.ranges_m[i] = valid ? static_cast<float>(r) : no_return;
  }
  return scan;
}

}  // namespace locstudio
