#pragma once
// The beams of one scan as the sensor models use them: range limits applied
// (nav2_amcl: laser_max_range / laser_min_range override the scan's when
// > 0; a reading <= range_min, >= range_max or not finite is a "no return"),
// an even subset of the beams, and each beam's bearing and endpoint in the
// base frame (through the laser mount T_base_laser), so a sensor model
// transforms an endpoint into the map with one rotation per particle.
// Buffers are reused from scan to scan.

#include <cstdint>
#include <vector>

#include "engine/sensors/sensor_types.h"

namespace locstudio {

class ScanBeams {
 public:
  // Selects beams: with max_beams > 0, max_beams of them spread evenly over
  // the scan (first and last included); otherwise every `stride`-th beam
  // from the first. min_range_m / max_range_m <= 0 keep the scan's limits.
  void Prepare(const LaserScan& scan, double min_range_m, double max_range_m, int max_beams, int stride = 1);

  std::size_t size() const { return range_.size(); }
  double range_max() const { return range_max_; }
  double range_min() const { return range_min_; }
  double angle_increment() const { return angle_increment_; }
  int stride() const { return stride_; }  // raw beams between consecutive selected ones (approximate for max_beams)
  // Laser origin in the base frame.
  double origin_x() const { return origin_x_; }
  double origin_y() const { return origin_y_; }

  // Per selected beam: the reading clamped to range_max (== range_max for
  // no-return readings), bearing in the base frame, endpoint in the base
  // frame (valid for hits only) and whether it is a hit.
  const std::vector<double>& range() const { return range_; }
  const std::vector<double>& bearing() const { return bearing_; }
  const std::vector<double>& end_x() const { return end_x_; }
  const std::vector<double>& end_y() const { return end_y_; }
  const std::vector<std::uint8_t>& hit() const { return hit_; }
  std::size_t hit_count() const { return hit_count_; }
  std::size_t scan_beam_count() const { return scan_beam_count_; }

 private:
  double range_max_ = 0.0;
  double range_min_ = 0.0;
  double angle_increment_ = 0.0;
  int stride_ = 1;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<double> range_, bearing_, end_x_, end_y_;
  std::vector<std::uint8_t> hit_;
  std::size_t hit_count_ = 0;
  std::size_t scan_beam_count_ = 0;
};

}  // namespace locstudio
