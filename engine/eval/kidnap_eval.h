#pragma once
// Judging a run on the kidnapped robot (Chen et al., "A Study of
// Sensor-Fusion Mechanism for Mobile Robot Global Localization", Sec. 7.3,
// Fig. 16): the robot is carried somewhere else without the odometry
// knowing, and the localizer must find it again.
//
// For each kidnap, the recovery is the first estimate after it that lies
// within position_tolerance_m and yaw_tolerance_deg of the ground truth and
// stays within them for hold_s (before the next kidnap, or the end of the
// run when that comes first: then the estimates up to it must all hold);
// recovery_s is the time from the kidnap to that estimate, and the kidnap
// is a true positive when recovery_s <= deadline_s (the paper counts a
// result as a true positive "only when the error is lower than a given
// threshold"; the deadline is ours, the issue's 2 s).
//
// For a relocalizing pipeline its attempts are judged too:
//  * a false relocalization is an accepted attempt whose pose is outside
//    the tolerance of the ground truth at its stamp;
//  * a trigger while tracking is an attempt made while the estimate (the
//    last pose at or before the attempt) was within the tolerance: the
//    tracker was not lost, so the attempt was not needed;
//  * accepted_s is the time from each kidnap to the first accepted attempt
//    within tolerance after it.
// The run's start counts as a kidnap when it is global (no initial pose):
// EvaluateGlobalStart gives its time to a correct pose the same way.

#include <limits>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"

namespace locstudio {

struct KidnapEvalConfig {
  double position_tolerance_m = 0.3;
  double yaw_tolerance_deg = 10.0;
  double hold_s = 1.0;      // the estimate stays within tolerance this long to count as recovered
  double deadline_s = 2.0;  // recovered within this: a true positive
};

struct Kidnap {
  Timestamp stamp = 0;
  Pose2 before;  // where the robot was lifted
  Pose2 after;   // where it was put down
  double translation_m() const { return (after.translation() - before.translation()).norm(); }
  double rotation_deg() const;
};

struct RelocEventRecord {
  Timestamp stamp = 0;
  bool accepted = false;
  Pose2 pose;
};

struct KidnapOutcome {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Kidnap kidnap;
  bool recovered = false;
  double recovery_s = kNaN;  // from the kidnap to the recovering estimate
  bool true_positive = false;
  double accepted_s = kNaN;  // from the kidnap to the first accepted attempt within tolerance
};

struct KidnapEvaluation {
  std::vector<KidnapOutcome> kidnaps;
  int attempts = 0;
  int accepted = 0;
  int false_relocalizations = 0;
  int triggers_while_tracking = 0;
  int true_positives() const;
};

// `estimate`'s poses in time order; `attempts` in time order (empty for a
// pipeline that does not relocalize).
KidnapEvaluation EvaluateKidnaps(const Trajectory& ground_truth, const Trajectory& estimate,
                                 const std::vector<Kidnap>& kidnaps, const std::vector<RelocEventRecord>& attempts,
                                 const KidnapEvalConfig& config = {});

// The same for a run started without a pose: the start as a kidnap at the
// estimate's first stamp.
KidnapOutcome EvaluateGlobalStart(const Trajectory& ground_truth, const Trajectory& estimate,
                                  const std::vector<Kidnap>& kidnaps, const KidnapEvalConfig& config = {});

}  // namespace locstudio
