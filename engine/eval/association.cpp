#include "engine/eval/association.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/eval/tum_compat.h"

namespace locstudio {

namespace {

struct Candidate {
  double difference = 0.0;  // seconds, as the script computes it
  std::uint32_t gt = 0;
  std::uint32_t est = 0;
};

// The script sorts (difference, gt stamp, est stamp) tuples; the indices
// order as the stamps do.
bool CandidateLess(const Candidate& a, const Candidate& b) {
  if (a.difference != b.difference) return a.difference < b.difference;
  if (a.gt != b.gt) return a.gt < b.gt;
  return a.est < b.est;
}

// a + b and a - b, saturated instead of overflowing (stamps near the int64 limits).
Timestamp AddSaturated(Timestamp a, Duration b) {
  Timestamp r = 0;
  if (__builtin_add_overflow(a, b, &r)) return b > 0 ? INT64_MAX : INT64_MIN;
  return r;
}
Timestamp SubSaturated(Timestamp a, Duration b) {
  Timestamp r = 0;
  if (__builtin_sub_overflow(a, b, &r)) return b < 0 ? INT64_MAX : INT64_MIN;
  return r;
}

// Margin of the nanosecond search window around the double test: far more
// than the rounding of a double stamp (~1e-7 s), far less than a frame.
constexpr Duration kWindowMargin = 1'000'000;

}  // namespace

const FieldTable<AssociationConfig>& AssociationConfig::Fields() {
  static const auto table = FieldTable<AssociationConfig>()
                                .Double("max_difference", &AssociationConfig::max_difference_s, "s", 0.0, 10.0,
                                        "largest stamp difference of an associated pose pair (exclusive)")
                                .Double("offset", &AssociationConfig::offset_s, "s", -3600.0, 3600.0,
                                        "time offset added to the estimate's stamps");
  return table;
}

Status AssociationConfig::Validate() const {
  if (!(max_difference_s > 0.0)) return InvalidArgument("max_difference: must be > 0 s");
  return Status::Ok();
}

std::vector<AssociatedPair> Associate(const Trajectory& gt, const Trajectory& est, const AssociationConfig& config) {
  std::vector<AssociatedPair> matches;
  if (gt.empty() || est.empty() || !(config.max_difference_s > 0.0)) return matches;
  const Duration window = AddSaturated(SecondsToStamp(config.max_difference_s), kWindowMargin);
  const Duration offset = SecondsToStamp(config.offset_s);
  const std::vector<double> s_gt = tum_compat::Seconds(gt);
  const std::vector<double> s_est = tum_compat::Seconds(est);

  // 1. All candidate pairs: for each gt pose, the estimates in a window
  //    around it (both are sorted), tested as associate.py tests them.
  std::vector<Candidate> candidates;
  const auto& est_poses = est.poses();
  for (std::size_t g = 0; g < gt.size(); ++g) {
    const Timestamp low = SubSaturated(SubSaturated(gt[g].stamp, offset), window);
    const Timestamp high = AddSaturated(SubSaturated(gt[g].stamp, offset), window);
    auto it = std::lower_bound(est_poses.begin(), est_poses.end(), low,
                               [](const StampedPose& p, Timestamp t) { return p.stamp < t; });
    for (; it != est_poses.end() && it->stamp <= high; ++it) {
      const auto e = static_cast<std::size_t>(it - est_poses.begin());
      const double difference = std::abs(s_gt[g] - (s_est[e] + config.offset_s));
      if (difference < config.max_difference_s) {
        candidates.push_back({difference, static_cast<std::uint32_t>(g), static_cast<std::uint32_t>(e)});
      }
    }
  }

  // 2. Greedy on the smallest difference, each pose used once.
  std::sort(candidates.begin(), candidates.end(), CandidateLess);
  std::vector<bool> gt_used(gt.size(), false);
  std::vector<bool> est_used(est.size(), false);
  for (const Candidate& c : candidates) {
    if (gt_used[c.gt] || est_used[c.est]) continue;
    gt_used[c.gt] = true;
    est_used[c.est] = true;
    matches.push_back({c.gt, c.est});
  }

  // 3. In gt order.
  std::sort(matches.begin(), matches.end(), [](const AssociatedPair& a, const AssociatedPair& b) {
    return a.gt_index != b.gt_index ? a.gt_index < b.gt_index : a.est_index < b.est_index;
  });
  return matches;
}

}  // namespace locstudio
