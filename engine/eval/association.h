#pragma once
// Stamp association of two trajectories, exactly as the TUM RGB-D
// benchmark's associate.py (Sturm et al., IROS 2012): every candidate pair
// with |t_gt - (t_est + offset)| < max_difference, sorted by that difference
// (ties by gt stamp, then est stamp), taken greedily so that each pose is
// used at most once; the result is sorted by gt stamp.

#include <cstddef>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"

namespace locstudio {

struct AssociationConfig {
  double max_difference_s = 0.02;  // largest |t_gt - (t_est + offset)| of a pair (exclusive)
  double offset_s = 0.0;           // added to the estimate's stamps

  static const FieldTable<AssociationConfig>& Fields();
  Status Validate() const;
};

struct AssociatedPair {
  std::size_t gt_index = 0;
  std::size_t est_index = 0;
};

// Differences are taken as the script takes them, between the stamps as
// doubles in seconds, so that ties break the same way. Poses with equal
// stamps are separate candidates (callers that want the script's
// one-pose-per-stamp dict keep the last of them first).
std::vector<AssociatedPair> Associate(const Trajectory& gt, const Trajectory& est, const AssociationConfig& config);

}  // namespace locstudio
