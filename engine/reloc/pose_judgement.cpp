#include "engine/reloc/pose_judgement.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace locstudio {

const FieldTable<PoseJudgementConfig>& PoseJudgementConfig::Fields() {
  using C = PoseJudgementConfig;
  static const auto table =
      FieldTable<C>()
          .Double("least_similarity", &C::least_similarity, "", 0.0, 0.999,
                  "l_nrs of Eq. 5: matches with a normalized similarity at or below it are never accepted")
          .Int("exponent", &C::exponent, "", 1, 100,
               "n of Eq. 5: the larger, the more similarity a large jump needs (the paper: 20)");
  return table;
}

Status PoseJudgementConfig::Validate() const {
  if (!(least_similarity >= 0.0 && least_similarity < 1.0)) {
    return InvalidArgument("least_similarity: must be in [0, 1), got " + std::to_string(least_similarity));
  }
  if (exponent < 1) return InvalidArgument("exponent: must be >= 1, got " + std::to_string(exponent));
  return Status::Ok();
}

double PoseThreshold(double d_nrs, double map_diagonal_m, const PoseJudgementConfig& config) {
  const double d = std::clamp(d_nrs, 0.0, 1.0), l = config.least_similarity;
  if (d <= l) return 0.0;
  const int n = config.exponent;
  // d^n - l d^(n-1) = d^(n-1) (d - l)
  return map_diagonal_m / (1.0 - l) * std::pow(d, n - 1) * (d - l);
}

std::vector<double> NormalizedSimilarities(const std::vector<double>& distances) {
  std::vector<double> out(distances.size(), 0.0);
  double worst = 0.0;
  for (double d : distances) {
    if (std::isfinite(d)) worst = std::max(worst, d);
  }
  if (!(worst > 0.0)) return out;
  for (std::size_t i = 0; i < distances.size(); ++i) {
    out[i] = std::isfinite(distances[i]) ? std::clamp(1.0 - distances[i] / worst, 0.0, 1.0) : 0.0;
  }
  return out;
}

PoseJudgement JudgePoseUpdate(const Pose2& candidate, const Pose2* current, double d_nrs, double map_diagonal_m,
                              const PoseJudgementConfig& config) {
  PoseJudgement j;
  j.t_pose_m = PoseThreshold(d_nrs, map_diagonal_m, config);
  j.below_least = !(std::clamp(d_nrs, 0.0, 1.0) > config.least_similarity);
  if (j.below_least) return j;
  if (current == nullptr) {
    j.accepted = true;
    return j;
  }
  j.judged = true;
  j.d_pose_m = (candidate.translation() - current->translation()).norm();
  j.accepted = j.d_pose_m < j.t_pose_m;
  return j;
}

}  // namespace locstudio
