#include "engine/eval/kidnap_eval.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

bool Within(const Pose2& estimate, const Pose2& truth, const KidnapEvalConfig& c) {
  return (estimate.translation() - truth.translation()).norm() < c.position_tolerance_m &&
         std::abs(AngleDiff(estimate.yaw(), truth.yaw())) * 180.0 / M_PI < c.yaw_tolerance_deg;
}

// Whether the estimate at `p` is within tolerance of the ground truth at
// its stamp (false where there is no ground truth).
bool Correct(const StampedPose& p, const Trajectory& gt, const KidnapEvalConfig& c) {
  const auto truth = gt.At(p.stamp);
  return truth && Within(p.pose.ToPose2(), truth->ToPose2(), c);
}

// The recovery in (from, until]: the first estimate within tolerance that
// stays within it for hold_s, or until `until` when that comes sooner.
KidnapOutcome Recovery(const Trajectory& gt, const Trajectory& est, const Kidnap& kidnap, Timestamp until,
                       const KidnapEvalConfig& c) {
  KidnapOutcome out;
  out.kidnap = kidnap;
  std::optional<Timestamp> good_since;
  Timestamp last = kidnap.stamp;
  for (const StampedPose& p : est) {
    if (p.stamp <= kidnap.stamp) continue;
    if (p.stamp > until) break;
    last = p.stamp;
    if (!Correct(p, gt, c)) {
      good_since.reset();
      continue;
    }
    if (!good_since) good_since = p.stamp;
    if (StampToSeconds(p.stamp - *good_since) >= c.hold_s) break;
  }
  if (good_since && (StampToSeconds(last - *good_since) >= c.hold_s || last >= until)) {
    out.recovered = true;
    out.recovery_s = StampToSeconds(*good_since - kidnap.stamp);
    out.true_positive = out.recovery_s <= c.deadline_s;
  }
  return out;
}

// The estimate's last pose at or before `t`, null when none.
const StampedPose* PoseBefore(const Trajectory& est, Timestamp t) {
  const auto& poses = est.poses();
  auto it =
      std::upper_bound(poses.begin(), poses.end(), t, [](Timestamp s, const StampedPose& p) { return s < p.stamp; });
  return it == poses.begin() ? nullptr : &*(it - 1);
}

}  // namespace

double Kidnap::rotation_deg() const { return std::abs(AngleDiff(after.yaw(), before.yaw())) * 180.0 / M_PI; }

int KidnapEvaluation::true_positives() const {
  return static_cast<int>(std::count_if(kidnaps.begin(), kidnaps.end(), [](const auto& k) { return k.true_positive; }));
}

KidnapEvaluation EvaluateKidnaps(const Trajectory& gt, const Trajectory& est, const std::vector<Kidnap>& kidnaps,
                                 const std::vector<RelocEventRecord>& attempts, const KidnapEvalConfig& c) {
  KidnapEvaluation out;
  const Timestamp end = est.empty() ? 0 : est.EndStamp();
  for (std::size_t k = 0; k < kidnaps.size(); ++k) {
    const Timestamp until = k + 1 < kidnaps.size() ? kidnaps[k + 1].stamp : end;
    KidnapOutcome o = Recovery(gt, est, kidnaps[k], until, c);
    for (const RelocEventRecord& a : attempts) {
      if (a.stamp <= kidnaps[k].stamp || a.stamp > until || !a.accepted) continue;
      const auto truth = gt.At(a.stamp);
      if (truth && Within(a.pose, truth->ToPose2(), c)) {
        o.accepted_s = StampToSeconds(a.stamp - kidnaps[k].stamp);
        break;
      }
    }
    out.kidnaps.push_back(o);
  }
  for (const RelocEventRecord& a : attempts) {
    ++out.attempts;
    const auto truth = gt.At(a.stamp);
    if (a.accepted) {
      ++out.accepted;
      if (truth && !Within(a.pose, truth->ToPose2(), c)) ++out.false_relocalizations;
    }
    const StampedPose* before = PoseBefore(est, a.stamp);
    if (before != nullptr && Correct(*before, gt, c)) ++out.triggers_while_tracking;
  }
  return out;
}

KidnapOutcome EvaluateGlobalStart(const Trajectory& gt, const Trajectory& est, const std::vector<Kidnap>& kidnaps,
                                  const KidnapEvalConfig& c) {
  Kidnap start;
  if (est.empty()) return KidnapOutcome{};
  start.stamp = est.StartStamp() - 1;  // the first estimate counts
  if (const auto truth = gt.At(est.StartStamp())) start.before = start.after = truth->ToPose2();
  const Timestamp until = kidnaps.empty() ? est.EndStamp() : kidnaps.front().stamp;
  KidnapOutcome o = Recovery(gt, est, start, until, c);
  o.kidnap.stamp = est.StartStamp();  // times are from it (1 ns later than the recovery measured from)
  return o;
}

}  // namespace locstudio
