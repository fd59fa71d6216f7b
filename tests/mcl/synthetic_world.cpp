#include "tests/mcl/synthetic_world.h"

#include <cmath>

#include "engine/core/rng.h"
#include "maps/raycast.h"

namespace locstudio::testing {

namespace {

void FillRect(OccupancyGrid& g, double x0, double x1, double y0, double y1) {
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const Eigen::Vector2d c = g.CellCenter(ix, iy);
      if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) g.Set(ix, iy, OccupancyGrid::kOccupied);
    }
  }
}

}  // namespace

std::shared_ptr<const OccupancyGrid> MakeRoomGrid() {
  // 12 m x 8 m at 5 cm, plus a 0.5 m unknown margin outside the walls.
  auto g = std::make_shared<OccupancyGrid>(260, 180, 0.05, Pose2(-0.5, -0.5, 0.0), OccupancyGrid::kUnknown);
  FillRect(*g, 0.0, 12.0, 0.0, 8.0);          // walls everywhere ...
  for (int iy = 0; iy < g->height(); ++iy) {  // ... then free inside
    for (int ix = 0; ix < g->width(); ++ix) {
      const Eigen::Vector2d c = g->CellCenter(ix, iy);
      if (c.x() > 0.1 && c.x() < 11.9 && c.y() > 0.1 && c.y() < 7.9) g->Set(ix, iy, OccupancyGrid::kFree);
    }
  }
  FillRect(*g, 4.0, 4.1, 0.0, 3.0);   // wall from the bottom
  FillRect(*g, 8.0, 12.0, 5.5, 5.6);  // wall from the right
  FillRect(*g, 2.0, 2.4, 5.8, 6.2);   // pillar
  FillRect(*g, 9.3, 9.7, 1.8, 2.2);   // pillar
  FillRect(*g, 6.2, 6.8, 6.2, 6.5);   // box
  FillRect(*g, 0.0, 1.0, 6.9, 7.0);   // shelf on the left wall
  return g;
}

std::vector<Pose2> DriveRoute(const std::vector<Eigen::Vector2d>& waypoints, double start_yaw, double speed_mps,
                              double yaw_rate_rps, double rate_hz) {
  std::vector<Pose2> out;
  const double dt = 1.0 / rate_hz;
  Eigen::Vector2d p = waypoints.front();
  double yaw = start_yaw;
  out.emplace_back(p.x(), p.y(), yaw);
  for (std::size_t w = 1; w < waypoints.size(); ++w) {
    const Eigen::Vector2d d = waypoints[w] - p;
    const double target = std::atan2(d.y(), d.x());
    while (std::abs(AngleDiff(target, yaw)) > 1e-9) {  // turn in place
      const double e = AngleDiff(target, yaw);
      yaw += std::copysign(std::min(std::abs(e), yaw_rate_rps * dt), e);
      out.emplace_back(p.x(), p.y(), yaw);
    }
    const double len = d.norm();
    const int steps = static_cast<int>(std::ceil(len / (speed_mps * dt)));
    const Eigen::Vector2d start = p;
    for (int s = 1; s <= steps; ++s) {
      p = start + d * (static_cast<double>(s) / steps);
      out.emplace_back(p.x(), p.y(), yaw);
    }
  }
  return out;
}

std::vector<Pose2> DefaultRoute() {
  return DriveRoute({{2.5, 1.5}, {2.5, 4.5}, {7.0, 4.5}, {7.0, 1.5}, {10.5, 3.5}, {10.5, 4.5}}, 0.0);
}

LaserScan SimulateScan(const OccupancyGrid& grid, const Pose2& T_map_base, const SimOptions& o,
                       std::uint64_t rng_seed) {
  Rng rng(rng_seed == 0 ? 1 : rng_seed);
  LaserScan scan;
  scan.angle_min_rad = static_cast<float>(-0.75 * M_PI);
  scan.angle_increment_rad = static_cast<float>(1.5 * M_PI / (o.beams - 1));
  scan.range_min_m = 0.05f;
  scan.range_max_m = static_cast<float>(o.range_max_m);
  scan.T_base_laser = o.T_base_laser;
  const Pose2 T_map_laser = T_map_base * o.T_base_laser;
  for (int i = 0; i < o.beams; ++i) {
    const double a = T_map_laser.yaw() + static_cast<double>(scan.AngleOf(static_cast<std::size_t>(i)));
    double r = CastRay(grid, T_map_laser.translation(), a, o.range_max_m);
    if (r < o.range_max_m && rng_seed != 0) r += rng.Gaussian(0.0, o.range_noise_m);
    scan.ranges_m.push_back(static_cast<float>(std::min(r, o.range_max_m)));
  }
  return scan;
}

SimRun Simulate(const OccupancyGrid& grid, const std::vector<Pose2>& truth, const SimOptions& o,
                const std::vector<std::size_t>& teleports) {
  SimRun run;
  run.kidnaps = teleports;
  Rng rng(o.seed);
  Pose2 odom(5.0, -3.0, 1.0);  // an arbitrary odometry frame
  const Timestamp dt = static_cast<Timestamp>(1e9 / o.rate_hz);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Timestamp stamp = static_cast<Timestamp>(k) * dt + 1'000'000'000;
    bool teleport = false;
    for (std::size_t t : teleports) teleport = teleport || t == k;
    if (k > 0 && !teleport) {
      const Pose2 step = truth[k - 1].Inverse() * truth[k];
      const double len = step.translation().norm();
      const double s = 1.0 + rng.Gaussian(0.0, o.odom_trans_noise);
      const double dyaw = step.yaw() * (1.0 + rng.Gaussian(0.0, o.odom_rot_noise)) +
                          rng.Gaussian(0.0, o.odom_rot_drift * std::sqrt(len * 10.0)) / std::sqrt(10.0);
      odom = odom * Pose2(step.x() * s, step.y() * s, dyaw);
    }
    Odometry od;
    od.stamp = stamp;
    od.T_odom_base = odom;
    run.log.Add(od);
    LaserScan scan = SimulateScan(grid, truth[k], o, rng.Fork());
    scan.stamp = stamp;
    run.log.Add(scan);
    run.truth.push_back(truth[k]);
    run.stamps.push_back(stamp);
  }
  return run;
}

}  // namespace locstudio::testing
