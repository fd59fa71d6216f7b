#include "engine/mcl/scan_beams.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

void ScanBeams::Prepare(const LaserScan& scan, double min_range_m, double max_range_m, int max_beams, int stride) {
  range_.clear();
  bearing_.clear();
  end_x_.clear();
  end_y_.clear();
  hit_.clear();
  hit_count_ = 0;
  const std::size_t n = scan.ranges_m.size();
  scan_beam_count_ = n;
  range_max_ = static_cast<double>(scan.range_max_m);
  if (max_range_m > 0.0) range_max_ = std::min(range_max_, max_range_m);
  range_min_ = static_cast<double>(scan.range_min_m);
  if (min_range_m > 0.0) range_min_ = std::max(range_min_, min_range_m);
  angle_increment_ = static_cast<double>(scan.angle_increment_rad);
  origin_x_ = scan.T_base_laser.x();
  origin_y_ = scan.T_base_laser.y();
  if (n == 0 || !(range_max_ > 0.0)) return;

  std::size_t count;
  if (max_beams > 0) {
    count = std::min(n, static_cast<std::size_t>(max_beams));
    stride_ = count > 1 ? static_cast<int>(std::max<std::size_t>(1, (n - 1) / (count - 1))) : 1;
  } else {
    stride_ = std::max(1, stride);
    count = (n + static_cast<std::size_t>(stride_) - 1) / static_cast<std::size_t>(stride_);
  }
  const double c = std::cos(scan.T_base_laser.yaw()), s = std::sin(scan.T_base_laser.yaw());
  for (std::size_t j = 0; j < count; ++j) {
    std::size_t i;
    if (max_beams > 0) {
      // Evenly spread, first and last beam included.
      i = count == 1 ? 0 : (j * (n - 1) + (count - 1) / 2) / (count - 1);
    } else {
      i = j * static_cast<std::size_t>(stride_);
    }
    const double r = static_cast<double>(scan.ranges_m[i]);
    const bool is_hit = std::isfinite(r) && r > range_min_ && r < range_max_;
    const double a = static_cast<double>(scan.AngleOf(i));
    const double ca = std::cos(a), sa = std::sin(a);
    const double rr = is_hit ? r : range_max_;
    range_.push_back(rr);
    bearing_.push_back(scan.T_base_laser.yaw() + a);
    end_x_.push_back(origin_x_ + rr * (c * ca - s * sa));
    end_y_.push_back(origin_y_ + rr * (s * ca + c * sa));
    hit_.push_back(is_hit ? 1 : 0);
    if (is_hit) ++hit_count_;
  }
}

}  // namespace locstudio
