#pragma once
// A pose graph in SE(2), optimized by non-linear least squares (Ceres):
// vertices are poses (x, y, yaw) in one global frame; each edge (i, j)
// measures the pose of j in the frame of i, Z_ij = T_i^-1 T_j, with residual
//
//   r_ij = L_ij [ R_i^T (t_j - t_i) - z_t ;  wrap(yaw_j - yaw_i - z_yaw) ],
//
// L_ij the square root of the edge's information (fixed sigmas or a matcher
// covariance), wrap() normalizing the yaw error into [-pi, pi). This is the
// sparse pose adjustment of Cartographer (Hess et al. 2016, "Real-time loop
// closure in 2D LIDAR SLAM", section IV, eq. (SPA) with the residual of
// eq. (3)), where vertices are both submaps and scans (nodes). Edges marked
// robust (the loop closures) get a robust loss rho(s) of scale c (Huber:
// s for s <= c^2, 2 c sqrt(s) - c^2 beyond; Cauchy: c^2 log(1 + s / c^2)),
// s = |r|^2, so a wrong loop closure far from its fit pulls with bounded
// force. Fixed vertices (at least one: the gauge) are held constant.
// Yaw is left unbounded during the solve and normalized after it.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"

namespace locstudio {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct PoseGraphEdge {
  std::size_t from = 0, to = 0;
  Pose2 measurement;  // T_from^-1 T_to
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
  bool robust = false;
};

struct PoseGraphSolveOptions {
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 1.0;  // c, in units of the whitened residual
  int max_iterations = 50;
};

struct PoseGraphSolveSummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double seconds = 0.0;
  std::string message;
};

// Square root information of independent sigmas (x, y in the `from` frame, yaw).
Eigen::Matrix3d SqrtInformationFromSigmas(double sigma_xy_m, double sigma_yaw_rad);

class PoseGraph2D {
 public:
  std::size_t AddVertex(const Pose2& initial, bool fixed = false);
  void AddEdge(const PoseGraphEdge& edge);  // CHECKs that both vertices exist

  std::size_t vertices() const { return poses_.size(); }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  Pose2 pose(std::size_t i) const;
  void SetPose(std::size_t i, const Pose2& pose);
  bool fixed(std::size_t i) const { return fixed_[i] != 0; }

  // Whitened residual norm |r_ij| of an edge at the current poses.
  double EdgeError(const PoseGraphEdge& edge) const;

  // Optimizes all non-fixed vertices in place.
  PoseGraphSolveSummary Optimize(const PoseGraphSolveOptions& options);

 private:
  std::vector<Eigen::Vector3d> poses_;  // x, y, yaw
  std::vector<char> fixed_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace locstudio
