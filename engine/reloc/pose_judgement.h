#pragma once
// The pose-update judgement of Li et al., global relocalization from a
// hybrid grid/keyframe map, Sec. 6.3 (Eq. 5): a relocalization is accepted
// only when the distance d_pose between its pose and the current pose is
// below a threshold T_pose that grows with the image similarity:
//   T_pose = s_map / (1 - l_nrs) * (d_nrs^n - l_nrs * d_nrs^(n-1)),
// s_map the diagonal of the cost map, l_nrs the least similarity
// considered, n the curve's exponent (20 in the paper). T_pose is 0 at
// d_nrs = l_nrs and s_map at d_nrs = 1; a match with d_nrs <= l_nrs is
// never accepted. Without a current pose there is nothing to judge and the
// relocalization is accepted (the paper: "such a judgement is not performed
// when no current pose is given").
//
// d_nrs = 1 - the min-max normalized GIST distance d_rs (Eq. 1). The paper
// normalizes "all the matching results" without saying over what set; our
// choice: over the query's distances to every keyframe of the library, with
// the minimum taken as 0 (an identical image), so a match's d_nrs is
// 1 - d_rs / d_worst, d_worst the query's largest distance. The best match
// then scores 1 only for an identical image, and a query whose best match
// is hardly closer than its worst scores near 0.
//
// d_pose is the planar distance between the two poses (metres); the paper
// gives no rotation term, nor do we.

#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"

namespace locstudio {

struct PoseJudgementConfig {
  double least_similarity = 0.7;  // l_nrs of Eq. 5 (the paper's Fig. 7-8 example)
  int exponent = 20;              // n of Eq. 5 (the paper's value)

  static const FieldTable<PoseJudgementConfig>& Fields();
  Status Validate() const;
};

// Eq. 5. `map_diagonal_m` is s_map; d_nrs outside [0, 1] is clamped.
// Returns 0 (nothing accepted) for d_nrs <= l_nrs.
double PoseThreshold(double d_nrs, double map_diagonal_m, const PoseJudgementConfig& config);

// d_nrs of each distance in `distances` (a query's d_rs to every keyframe),
// as the header says: 1 - d / max(distances); all 0 when the largest is 0
// or the list is empty.
std::vector<double> NormalizedSimilarities(const std::vector<double>& distances);

struct PoseJudgement {
  bool accepted = false;
  double d_pose_m = 0.0;     // 0 without a current pose
  double t_pose_m = 0.0;     // Eq. 5's threshold for this match
  bool judged = false;       // false: no current pose, accepted unjudged
  bool below_least = false;  // d_nrs <= l_nrs: refused whatever the distance
};

// The judgement of a relocalization to `candidate` with similarity `d_nrs`
// against `current` (null: none).
PoseJudgement JudgePoseUpdate(const Pose2& candidate, const Pose2* current, double d_nrs, double map_diagonal_m,
                              const PoseJudgementConfig& config);

}  // namespace locstudio
