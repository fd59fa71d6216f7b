#include "engine/eval/tum_compat.h"

#include <charconv>
#include <cmath>
#include <string>

namespace locstudio::tum_compat {

double Seconds(Timestamp stamp) {
  // FormatSeconds(.., 9) is exact; from_chars rounds it correctly, as
  // Python's float() does with the file's text.
  const std::string text = FormatSeconds(stamp, 9);
  double value = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

std::vector<double> Seconds(const Trajectory& trajectory) {
  std::vector<double> s;
  s.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) s.push_back(Seconds(p.stamp));
  return s;
}

Trajectory LastPosePerStamp(const Trajectory& trajectory) {
  std::vector<StampedPose> poses;
  poses.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) {
    if (!poses.empty() && poses.back().stamp == p.stamp) {
      poses.back() = p;
    } else {
      poses.push_back(p);
    }
  }
  Trajectory out(std::move(poses));
  out.name = trajectory.name;
  return out;
}

std::size_t FindClosestIndex(const std::vector<double>& sorted, double t) {
  std::size_t begin = 0, end = sorted.size(), best = 0;
  double best_difference = std::abs(sorted[0] - t);
  while (begin < end) {
    const std::size_t middle = (begin + end) / 2;
    const double difference = std::abs(sorted[middle] - t);
    if (difference < best_difference) {
      best_difference = difference;
      best = middle;
    }
    if (sorted[middle] == t) return middle;
    if (sorted[middle] > t) {
      end = middle;
    } else {
      begin = middle + 1;
    }
  }
  return best;
}

}  // namespace locstudio::tum_compat
