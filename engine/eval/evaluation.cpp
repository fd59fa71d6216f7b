#include "engine/eval/evaluation.h"

#include <algorithm>
#include <cmath>

#include "engine/eval/tum_compat.h"

namespace locstudio {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// " 'name'" for messages, or nothing when the trajectory has no name.
std::string Named(const Trajectory& t) { return t.name.empty() ? std::string() : " '" + t.name + "'"; }

}  // namespace

const FieldTable<EvaluationConfig>& EvaluationConfig::Fields() {
  static const auto table =
      FieldTable<EvaluationConfig>()
          .Choice("align", &EvaluationConfig::align, {"se3", "sim3", "se2", "none"},
                  "alignment of the estimate onto the ground truth before ATE")
          .Int("align_first_n", &EvaluationConfig::align_first_n, "", 0, 1000000000,
               "pairs used to align: 0 all, 1 first pose only (origin), N the first N positions")
          .Double("max_difference", &EvaluationConfig::max_difference_s, "s", 0.0, 10.0,
                  "largest stamp difference of an associated ground-truth / estimate pair")
          .Double("offset", &EvaluationConfig::offset_s, "s", -3600.0, 3600.0,
                  "time offset added to the estimate's stamps")
          .Double("rpe_delta", &EvaluationConfig::rpe_delta, "", 0.0, 1e9,
                  "distance between the two poses of an RPE pair, in rpe_delta_unit")
          .Choice("rpe_delta_unit", &EvaluationConfig::rpe_delta_unit, {"s", "f", "m"},
                  "unit of rpe_delta: s seconds, f frames, m metres travelled")
          .Double("gt_point_max_difference", &EvaluationConfig::gt_point_max_difference_s, "s", 0.0, 3600.0,
                  "a ground-truth point needs an estimated pose at most this far in time");
  return table;
}

Status EvaluationConfig::Validate() const {
  if (!(max_difference_s > 0.0)) return InvalidArgument("max_difference: must be > 0 s");
  if (!(rpe_delta > 0.0)) return InvalidArgument("rpe_delta: must be > 0");
  if (rpe_delta_unit == "f" && (rpe_delta != std::round(rpe_delta) || rpe_delta < 1.0)) {
    return InvalidArgument("rpe_delta: must be a whole number of frames (>= 1) when rpe_delta_unit is f");
  }
  return Status::Ok();
}

ErrorStats ComputeStats(std::vector<double> values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) {
    sum += v;
    s.sse += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(s.sse / n);
  double var = 0.0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  const std::size_t mid = values.size() / 2;
  s.median = values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
  return s;
}

ErrorTable ErrorTable::FromStats(const ErrorStats& stats) {
  return {stats.max, stats.mean, stats.rmse, stats.sse, stats.count};
}

ErrorTable FromStats(const ErrorStats& stats) { return ErrorTable::FromStats(stats); }

Expected<AteResult> ComputeAte(const Trajectory& gt_in, const Trajectory& est_in, const EvaluationConfig& config) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "evaluate"));
  // One pose per stamp, the last, as the scripts' dicts keep them.
  const Trajectory gt = tum_compat::LastPosePerStamp(gt_in);
  const Trajectory est = tum_compat::LastPosePerStamp(est_in);
  LS_ASSIGN_OR_RETURN(const AlignMode mode, ParseAlignMode(config.align));
  if (gt.empty()) return DataError("ATE: the ground-truth trajectory" + Named(gt) + " is empty");
  if (est.empty()) return DataError("ATE: the estimated trajectory" + Named(est) + " is empty");

  // 1. Associate stamps (associate.py).
  const std::vector<AssociatedPair> pairs = Associate(gt, est, {config.max_difference_s, config.offset_s});
  if (pairs.empty()) {
    return DataError("ATE: no pose of the estimate" + Named(est) + " is within " +
                     std::to_string(config.max_difference_s) + " s of a pose of the ground truth" + Named(gt) +
                     " (same clock? see evaluate.offset)");
  }

  // 2. Align the estimate onto the ground truth (Umeyama; evaluate_ate.py's align()).
  AteResult r;
  r.pairs = pairs.size();
  const std::size_t n_align =
      config.align_first_n == 0 ? pairs.size() : std::min(pairs.size(), static_cast<std::size_t>(config.align_first_n));
  if (config.align_first_n == 1) {
    r.alignment = AlignFirstPose(gt[pairs[0].gt_index].pose, est[pairs[0].est_index].pose, mode);
  } else {
    std::vector<Eigen::Vector3d> p_gt, p_est;
    p_gt.reserve(n_align);
    p_est.reserve(n_align);
    for (std::size_t k = 0; k < n_align; ++k) {
      p_gt.push_back(gt[pairs[k].gt_index].pose.translation());
      p_est.push_back(est[pairs[k].est_index].pose.translation());
    }
    LS_ASSIGN_OR_RETURN(r.alignment, Align(p_gt, p_est, mode));
  }

  // 3. Error per pair: |aligned est - gt|, and the rotation left between them.
  std::vector<double> rotation_deg;
  r.stamps.reserve(pairs.size());
  r.errors_m.reserve(pairs.size());
  rotation_deg.reserve(pairs.size());
  for (const AssociatedPair& p : pairs) {
    const Pose3& T_gt = gt[p.gt_index].pose;
    const Pose3 T_aligned = ApplyAlignment(r.alignment, est[p.est_index].pose);
    r.stamps.push_back(gt[p.gt_index].stamp);
    r.errors_m.push_back((T_aligned.translation() - T_gt.translation()).norm());
    rotation_deg.push_back((T_gt.Inverse() * T_aligned).RotationAngle() * kRadToDeg);
  }
  r.translation_m = ComputeStats(r.errors_m);
  r.rotation_deg = ComputeStats(std::move(rotation_deg));
  return r;
}

Expected<EvaluationResult> Evaluate(const Trajectory& gt, const Trajectory& est, const EvaluationConfig& config,
                                    const std::vector<GroundTruthPoint>* gt_points) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "evaluate"));
  EvaluationResult r;
  r.gt_name = gt.name;
  r.est_name = est.name;
  r.config = config;
  LS_ASSIGN_OR_RETURN(r.ate, ComputeAte(gt, est, config));
  LS_ASSIGN_OR_RETURN(r.rpe, ComputeRpe(gt, est, config));
  r.ate_table = FromStats(r.ate.translation_m);
  r.rpe_table = FromStats(r.rpe.translation_m);
  EvaluationConfig per_10m = config;
  per_10m.rpe_delta = 10.0;
  per_10m.rpe_delta_unit = "m";
  if (auto drift = ComputeRpe(gt, est, per_10m); drift.ok()) r.drift_10m_m = drift->translation_m;
  if (gt_points != nullptr && !gt_points->empty()) {
    LS_ASSIGN_OR_RETURN(GtPointsResult points, ComputeGtPointErrors(*gt_points, est, config));
    r.gt_points = std::move(points);
  }
  return r;
}

}  // namespace locstudio
