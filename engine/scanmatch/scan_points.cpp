#include "engine/scanmatch/scan_points.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace locstudio {

void ScanToPoints(const LaserScan& scan, double max_range_m, std::vector<Eigen::Vector2d>* points_base) {
  points_base->clear();
  const bool has_max = scan.range_max_m > 0.0f;
  const Eigen::Matrix2d R = scan.T_base_laser.rotation();
  const Eigen::Vector2d t = scan.T_base_laser.translation();
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float reading = scan.ranges_m[i];
    const double r = static_cast<double>(reading);
    if (!std::isfinite(r) || r <= 0.0 || r < static_cast<double>(scan.range_min_m) || r > max_range_m) continue;
    if (has_max && reading >= scan.range_max_m) continue;  // no return
    const double a = static_cast<double>(scan.angle_min_rad) +
                     static_cast<double>(i) * static_cast<double>(scan.angle_increment_rad);
    points_base->push_back(R * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)) + t);
  }
}

PointSpread ComputePointSpread(const std::vector<Eigen::Vector2d>& points) {
  PointSpread s;
  if (points.size() < 3) return s;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& p : points) sum += p;
  s.mean = sum / static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d d = p - s.mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov, Eigen::EigenvaluesOnly);
  s.eigenvalues = eig.eigenvalues().cwiseMax(0.0);
  s.rank_ratio = s.eigenvalues(1) > 0.0 ? s.eigenvalues(0) / s.eigenvalues(1) : 0.0;
  return s;
}

}  // namespace locstudio
