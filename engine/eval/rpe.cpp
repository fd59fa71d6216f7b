// Relative pose error with a fixed delta, following the TUM benchmark's
// evaluate_rpe.py (--fixed_delta) step by step.
#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/eval/evaluation.h"
#include "engine/eval/tum_compat.h"

namespace locstudio {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

using IndexPair = std::pair<std::size_t, std::size_t>;

// Pairs (i, j) of estimated poses one delta apart; `seconds` are the
// estimate's stamps as the script holds them.
std::vector<IndexPair> FixedDeltaPairs(const Trajectory& est, const std::vector<double>& seconds,
                                       const EvaluationConfig& config) {
  std::vector<IndexPair> pairs;
  const std::size_t n = est.size();
  const std::size_t last = n - 1;
  if (config.rpe_delta_unit == "s") {
    // j = the pose closest in time to stamp_i + delta; the script drops a
    // pair whose j is the last pose (where a delta past the end lands).
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = tum_compat::FindClosestIndex(seconds, seconds[i] + config.rpe_delta);
      if (j != last) pairs.emplace_back(i, j);
    }
  } else if (config.rpe_delta_unit == "f") {
    // The script's closest frame index to i + delta, same rule for the last pose.
    const auto delta = static_cast<std::size_t>(std::llround(config.rpe_delta));
    for (std::size_t i = 0; i + delta < last; ++i) pairs.emplace_back(i, i + delta);
  } else {
    // Metres: the first pose after i whose path length from i reaches delta.
    std::vector<double> travelled(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      travelled[k] = travelled[k - 1] + (est[k].pose.translation() - est[k - 1].pose.translation()).norm();
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // travelled is non-decreasing, so a binary search finds it.
      const auto it = std::partition_point(travelled.begin() + static_cast<std::ptrdiff_t>(i) + 1, travelled.end(),
                                           [&](double d) { return d - travelled[i] < config.rpe_delta; });
      if (it == travelled.end()) break;  // later poses have even less path ahead
      pairs.emplace_back(i, static_cast<std::size_t>(it - travelled.begin()));
    }
  }
  return pairs;
}

// numpy.median of the stamp spacing (the mean of the middle two for an even count).
double MedianSpacing(const std::vector<double>& seconds) {
  std::vector<double> d;
  d.reserve(seconds.size() - 1);
  for (std::size_t k = 1; k < seconds.size(); ++k) d.push_back(seconds[k] - seconds[k - 1]);
  std::sort(d.begin(), d.end());
  const std::size_t mid = d.size() / 2;
  return d.size() % 2 == 1 ? d[mid] : 0.5 * (d[mid - 1] + d[mid]);
}

Pose3 ScaleTranslation(const Pose3& T, double scale) { return {T.rotation(), scale * T.translation()}; }

}  // namespace

Expected<RpeResult> ComputeRpe(const Trajectory& gt_in, const Trajectory& est_in, const EvaluationConfig& config) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "evaluate"));
  // One pose per stamp, the last, as the script's dicts keep them.
  const Trajectory gt = tum_compat::LastPosePerStamp(gt_in);
  const Trajectory est = tum_compat::LastPosePerStamp(est_in);
  if (gt.size() < 2) return DataError("RPE needs at least 2 ground-truth poses, got " + std::to_string(gt.size()));
  if (est.size() < 2) return DataError("RPE needs at least 2 estimated poses, got " + std::to_string(est.size()));

  // The script's --scale: for sim3, the scale of the ATE alignment.
  double scale = 1.0;
  if (config.align == "sim3") {
    LS_ASSIGN_OR_RETURN(const AteResult ate, ComputeAte(gt, est, config));
    scale = ate.alignment.scale;
  }

  const std::vector<double> s_gt = tum_compat::Seconds(gt);
  const std::vector<double> s_est = tum_compat::Seconds(est);
  const std::vector<IndexPair> pairs = FixedDeltaPairs(est, s_est, config);
  const double max_gt_gap = 2.0 * MedianSpacing(s_gt);

  RpeResult r;
  for (const auto& [i, j] : pairs) {
    // The gt poses closest in time; too far from either stamp drops the pair.
    const double t0 = s_est[i] + config.offset_s;
    const double t1 = s_est[j] + config.offset_s;
    const std::size_t g0 = tum_compat::FindClosestIndex(s_gt, t0);
    const std::size_t g1 = tum_compat::FindClosestIndex(s_gt, t1);
    if (std::abs(s_gt[g0] - t0) > max_gt_gap || std::abs(s_gt[g1] - t1) > max_gt_gap) continue;

    // evaluate_rpe.py: error = ominus(scale(ominus(est_j, est_i)), ominus(gt_j, gt_i))
    // with ominus(a, b) = a^-1 b, i.e. E = (est_i^-1 est_j) (gt_i^-1 gt_j)^-1.
    // (Its rotation angle equals that of (gt_i^-1 gt_j)^-1 (est_i^-1 est_j) of
    // the benchmark paper; the translation differs by the rotation error.)
    const Pose3 motion_est = ScaleTranslation(est[i].pose.Inverse() * est[j].pose, scale);
    const Pose3 motion_gt = gt[g0].pose.Inverse() * gt[g1].pose;
    const Pose3 error = motion_est * motion_gt.Inverse();
    r.stamps.push_back(est[i].stamp);
    r.translation_errors_m.push_back(error.translation().norm());
    r.rotation_errors_deg.push_back(error.RotationAngle() * kRadToDeg);
  }
  if (r.stamps.empty()) {
    return DataError("RPE: no pose pair " + std::to_string(config.rpe_delta) + " " + config.rpe_delta_unit +
                     " apart has ground-truth poses within " + std::to_string(max_gt_gap) +
                     " s (2 x the median ground-truth period) of both its stamps");
  }
  r.pairs = r.stamps.size();
  r.translation_m = ComputeStats(r.translation_errors_m);
  r.rotation_deg = ComputeStats(r.rotation_errors_deg);
  return r;
}

}  // namespace locstudio
