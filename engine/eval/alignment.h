#pragma once
// Trajectory alignment: the rigid (or similarity) transform that best maps
// estimated positions onto ground-truth positions in the least-squares
// sense, Umeyama, "Least-squares estimation of transformation parameters
// between two point patterns", IEEE TPAMI 13(4), 1991 (the closed form the
// TUM benchmark's evaluate_ate.py uses, there without scale).

#include <Eigen/Core>
#include <cstddef>
#include <string_view>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/status.h"

namespace locstudio {

enum class AlignMode {
  kSE3,   // rotation + translation
  kSim3,  // rotation + translation + scale (monocular estimates)
  kSE2,   // rotation about z + x, y translation; z is left as it is
  kNone,  // identity
};

// "se3" | "sim3" | "se2" | "none".
Expected<AlignMode> ParseAlignMode(std::string_view text);
const char* AlignModeName(AlignMode mode);

// gt ~= scale * (T_gt_est.rotation() * est) + T_gt_est.translation().
struct AlignmentResult {
  Pose3 T_gt_est;
  double scale = 1.0;
  std::size_t points_used = 0;
};

// Minimizes sum_i |gt_i - (s R est_i + t)|^2 (s = 1 except for kSim3).
// Errors: different lengths, no points, or (kSim3) estimates all at one point.
Expected<AlignmentResult> Align(const std::vector<Eigen::Vector3d>& gt, const std::vector<Eigen::Vector3d>& est,
                                AlignMode mode);

// Origin-only alignment: makes the first estimated pose coincide with the
// first ground-truth pose, T = gt0 * est0^-1 (kSE2: the planar part of it,
// z untouched; kNone: identity; scale 1).
AlignmentResult AlignFirstPose(const Pose3& gt0, const Pose3& est0, AlignMode mode);

// The estimate expressed in the ground-truth frame.
Eigen::Vector3d ApplyAlignment(const AlignmentResult& alignment, const Eigen::Vector3d& p_est);
Pose3 ApplyAlignment(const AlignmentResult& alignment, const Pose3& T_est);

}  // namespace locstudio
