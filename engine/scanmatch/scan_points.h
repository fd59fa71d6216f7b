#pragma once
// A laser scan as 2-D points in the robot base frame, and the spread of those
// points (the rank-deficiency measure of the VACF paper, section 2.1: in a
// corridor the endpoints lie along one principal direction, so the smaller
// eigenvalue of their covariance approaches zero).

#include <vector>

#include <Eigen/Core>

#include "engine/sensors/sensor_types.h"

namespace locstudio {

// Endpoints of the valid readings (finite, > 0, >= range_min, < range_max,
// <= max_range_m) in the base frame, in beam order. Reuses `points_base`.
void ScanToPoints(const LaserScan& scan, double max_range_m, std::vector<Eigen::Vector2d>* points_base);

struct PointSpread {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d eigenvalues = Eigen::Vector2d::Zero();  // of the covariance, ascending, m^2
  // eigenvalues(0) / eigenvalues(1); 0 for fewer than 3 points or no spread.
  double rank_ratio = 0.0;
};

PointSpread ComputePointSpread(const std::vector<Eigen::Vector2d>& points);

}  // namespace locstudio
