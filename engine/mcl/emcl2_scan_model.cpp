#include "engine/mcl/emcl2_scan_model.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

Emcl2ScanModel::Emcl2ScanModel(const OccupancyGrid& grid, double max_dist)
    : field_(grid, max_dist),
      origin_(grid.origin()),
      origin_cos_(std::cos(grid.origin().yaw())),
      origin_sin_(std::sin(grid.origin().yaw())),
      resolution_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()),
      width_(grid.width()),
      height_(grid.height()) {
  value_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const double d = static_cast<double>(field_.AtCell(ix, iy));
      value_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix)] =
          static_cast<float>(std::max(0.0, 1.0 - d / max_dist));
    }
  }
}

std::size_t Emcl2ScanModel::SetScan(const LaserScan& scan, double min_range_m, double max_range_m,
                                    int scan_increment) {
  beams_.Prepare(scan, min_range_m, max_range_m, /*max_beams=*/0, scan_increment);
  valid_x_.clear();
  valid_y_.clear();
  valid_index_.clear();
  for (std::size_t b = 0; b < beams_.size(); ++b) {
    if (!beams_.hit()[b]) continue;
    valid_x_.push_back(beams_.end_x()[b] * inv_resolution_);
    valid_y_.push_back(beams_.end_y()[b] * inv_resolution_);
    valid_index_.push_back(b);
  }
  return valid_x_.size();
}

double Emcl2ScanModel::valid_fraction() const {
  return beams_.size() == 0 ? 0.0 : static_cast<double>(beams_.hit_count()) / static_cast<double>(beams_.size());
}

Emcl2ScanModel::GridPose Emcl2ScanModel::ToGrid(const Pose2& T) const {
  const double rx = T.x() - origin_.x(), ry = T.y() - origin_.y();
  GridPose g;
  g.x = (origin_cos_ * rx + origin_sin_ * ry) * inv_resolution_;
  g.y = (-origin_sin_ * rx + origin_cos_ * ry) * inv_resolution_;
  g.yaw = T.yaw() - origin_.yaw();
  g.c = std::cos(g.yaw);
  g.s = std::sin(g.yaw);
  return g;
}

float Emcl2ScanModel::Value(double x, double y) const {
  const GridPose g = ToGrid(Pose2(x, y, 0.0));
  return CellValue(g.x, g.y);
}

double Emcl2ScanModel::Likelihood(const Pose2& T) const {
  const GridPose g = ToGrid(T);
  const std::size_t n = valid_x_.size();
  const double* ex = valid_x_.data();
  const double* ey = valid_y_.data();
  double sum = 0.0;
  for (std::size_t b = 0; b < n; ++b) {
    sum += static_cast<double>(CellValue(g.x + g.c * ex[b] - g.s * ey[b], g.y + g.s * ex[b] + g.c * ey[b]));
  }
  return sum;
}

bool Emcl2ScanModel::IsPenetrating(double ox, double oy, double range, double direction, double* hit_x,
                                   double* hit_y) const {
  // emcl2: from one cell out to the reading, in steps of one cell.
  const double c = std::cos(direction), s = std::sin(direction);
  bool hit = false;
  for (double d = 1.0; d < range; d += 1.0) {
    const double x = ox + d * c, y = oy + d * s;
    const float v = CellValue(x, y);
    if (!hit && v > 0.99f) {
      hit = true;
      *hit_x = x;
      *hit_y = y;
    } else if (hit && v == 0.0f) {
      return true;  // open space behind the wall
    }
  }
  return false;
}

bool Emcl2ScanModel::WallConflict(Pose2* T, double range_threshold, bool sensor_reset, bool reverse) const {
  // Everything in grid cells; the laser origin of this pose first.
  const GridPose g = ToGrid(*T);
  const double lox = beams_.origin_x() * inv_resolution_, loy = beams_.origin_y() * inv_resolution_;
  const double ox = g.x + g.c * lox - g.s * loy;
  const double oy = g.y + g.s * lox + g.c * loy;
  const double span_per_beam = std::abs(beams_.angle_increment()) * beams_.stride();
  const std::size_t n = valid_index_.size();
  int run = 0;
  double r1 = 0, a1 = 0, hx1 = 0, hy1 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t b = valid_index_[reverse ? n - 1 - k : k];
    const double range = beams_.range()[b] * inv_resolution_;
    const double a = g.yaw + beams_.bearing()[b];
    double hx = 0, hy = 0;
    if (IsPenetrating(ox, oy, range, a, &hx, &hy)) {
      if (run == 0) {
        r1 = range;
        a1 = a;
        hx1 = hx;
        hy1 = hy;
      }
      ++run;
    } else {
      run = 0;
    }
    if (run == 0 || run * span_per_beam < range_threshold) continue;
    if (sensor_reset) {
      // emcl2's sensorReset: shift the pose by the mean hit - mean endpoint
      // of the run's first and last beam, turn it by the angle between the
      // hit chord and the endpoint chord.
      const double p1x = ox + r1 * std::cos(a1), p1y = oy + r1 * std::sin(a1);
      const double p2x = ox + range * std::cos(a), p2y = oy + range * std::sin(a);
      const double dgx = 0.5 * (hx1 + hx) - 0.5 * (p1x + p2x);
      const double dgy = 0.5 * (hy1 + hy) - 0.5 * (p1y + p2y);
      const double dtheta = std::atan2(p2y - p1y, p2x - p1x) - std::atan2(hy - hy1, hx - hx1);
      // Grid-cell shift back to metres in the map frame.
      const double dx = (origin_cos_ * dgx - origin_sin_ * dgy) * resolution_;
      const double dy = (origin_sin_ * dgx + origin_cos_ * dgy) * resolution_;
      *T = Pose2(T->x() + dx, T->y() + dy, T->yaw() - dtheta);
    }
    return true;
  }
  return false;
}

}  // namespace locstudio
