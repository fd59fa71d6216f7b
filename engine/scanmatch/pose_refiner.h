#pragma once
// Least-squares refinement of a scan's pose against a MatchGrid's local
// surfaces: Levenberg-Marquardt damped Gauss-Newton on
//
//   E(x) = sum_i huber(r_i(x)) / sigma^2 + |x - x_prior|^2_W,
//
// x = (tx, ty, theta). Each point q_i = T(x) p_i is paired with the obstacle
// nearest to its cell: against a line, r_i = n . (q_i - o) (point-to-line,
// Censi 2008); against a blob, r_i = |q_i - o| (point-to-point); points with
// no obstacle within max_distance, or only an isolated one, are left out.
// The prior term (the translation / rotation weights of Cartographer's Ceres
// scan matcher) pulls toward the predicted pose with the odometry's standard
// deviations, so an unconstrained direction (a corridor's axis) stays at the
// prediction.
//
// The result carries the Hessian J^T W J of the scan term alone, whose
// translational Schur complement shows how well the scan pins the position
// (DegeneracyRatio; cf. Zhang, Kaess & Singh 2016, "On degeneracy of
// optimization-based state estimation problems"), and the full information
// matrix for the covariance.

#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/scanmatch/match_grid.h"

namespace locstudio {

// The residual's standard deviation sigma is the grid's (MatchGridParams::
// sigma_m): the endpoint noise the likelihood is made for.
struct PoseRefineParams {
  int max_iterations = 20;
  double huber_m = 0.1;                    // residuals beyond this get linear cost
  double prior_translation_sigma_m = 0.1;  // per scan
  double prior_rotation_sigma_rad = 0.2;   // per scan

  static const FieldTable<PoseRefineParams>& Fields();
  Status Validate() const { return Status::Ok(); }
};

struct PoseRefineResult {
  Pose2 T_map_base;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();       // scan + prior, at the result
  Eigen::Matrix3d scan_information = Eigen::Matrix3d::Zero();  // scan term only
  int iterations = 0;
  bool converged = false;
  int inliers = 0;
  double rms_residual_m = 0.0;  // over the inliers (point-to-line or point-to-point distance)
};

PoseRefineResult RefinePose(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points_base,
                            const Pose2& initial, const Pose2& prior, const PoseRefineParams& params);

// The 2x2 Schur complement S = H_tt - H_tr H_rr^-1 H_rt of a 3x3
// information matrix is the information on position once heading is solved
// for. ratio = smallest / largest eigenvalue of S: ~1 in a room, ~0 in a
// corridor, whose axis is then weak_direction (the eigenvector of the
// smallest eigenvalue, unit length).
struct Degeneracy {
  double ratio = 0.0;
  Eigen::Vector2d weak_direction = Eigen::Vector2d::UnitX();
};
Degeneracy AnalyzeDegeneracy(const Eigen::Matrix3d& information);
inline double DegeneracyRatio(const Eigen::Matrix3d& information) { return AnalyzeDegeneracy(information).ratio; }

}  // namespace locstudio
