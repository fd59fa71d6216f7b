#pragma once
// Weighted pose samples and the particle-filter operations every MCL
// variant shares: normalization, effective sample size, low-variance
// resampling (Thrun et al., Probabilistic Robotics, Table 4.4), the weighted
// mean with a circular mean for yaw and its covariance, and sampling an
// initial Gaussian cloud.

#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/core/rng.h"

namespace locstudio {

struct PoseSample {
  Pose2 pose;  // T_map_base
  double weight = 0.0;
};

// Mean and spread of a weighted sample set.
struct PoseStatistics {
  Pose2 mean;                                            // circular mean for yaw
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // x, y, yaw (yaw deviations wrapped)
  double spread_m = 0.0;                                 // sqrt of the largest eigenvalue of the xy block
  double spread_rad = 0.0;                               // sqrt of the yaw variance
};

// Divides by the weight sum and returns it; a sum that is not positive and
// finite sets uniform weights instead (and is returned as is).
double NormalizeWeights(std::vector<PoseSample>& samples);

// 1 / sum(w_i^2) of normalized weights (N for uniform weights).
double EffectiveSampleSize(const std::vector<PoseSample>& samples);

// Low-variance (systematic) resampling: `count` draws with one random offset
// r in [0, 1/count) and the comb r + m/count over the cumulative normalized
// weights. Every input i is drawn floor or ceil of count * w_i times, and in
// expectation exactly count * w_i. Output weights are 1/count, or with
// keep_weights the drawn particles' own weights (as emcl2's resampling
// copies them, which compounds past likelihoods). `out` must not alias
// `in`; its capacity is reused.
void LowVarianceResample(const std::vector<PoseSample>& in, std::size_t count, Rng& rng, std::vector<PoseSample>* out,
                         bool keep_weights = false);

// Weighted statistics of the (not necessarily normalized) weights.
PoseStatistics ComputeStatistics(const std::vector<PoseSample>& samples);

// `count` samples of N(mean, covariance) on (x, y, yaw), weights 1/count.
// The covariance is symmetrized and negative eigenvalues are clamped to 0.
void SampleGaussianCloud(const Pose2& mean, const Eigen::Matrix3d& covariance, std::size_t count, Rng& rng,
                         std::vector<PoseSample>* out);

// The motion-threshold test of nav2_amcl ("update_min_d", "update_min_a"):
// true when the base moved more than min_d (m) or turned more than min_a
// (rad) since the last filter update. Both thresholds <= 0 means every scan.
// (nav2 compares the x and y odometry differences separately; we use the
// distance, which does not depend on the odometry frame's orientation.)
bool MotionExceeds(const Pose2& motion, double min_d, double min_a);

}  // namespace locstudio
