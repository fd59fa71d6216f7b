#include "engine/mapping/slam/pose_graph_2d.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "engine/core/check.h"

namespace locstudio {

namespace {

template <typename T>
T WrapAngle(const T& a) {
  using std::floor;
  const T two_pi = T(2.0 * M_PI);
  return a - two_pi * floor((a + T(M_PI)) / two_pi);
}

// The residual of the header comment (Hess et al. 2016, eq. (3)).
struct RelativePoseCost {
  RelativePoseCost(const Pose2& z, const Eigen::Matrix3d& sqrt_information)
      : zx(z.x()), zy(z.y()), zyaw(z.yaw()), L(sqrt_information) {}

  template <typename T>
  bool operator()(const T* const a, const T* const b, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T e[3] = {c * dx + s * dy - T(zx), -s * dx + c * dy - T(zy), WrapAngle(b[2] - a[2] - T(zyaw))};
    for (int r = 0; r < 3; ++r) {
      residual[r] = T(L(r, 0)) * e[0] + T(L(r, 1)) * e[1] + T(L(r, 2)) * e[2];
    }
    return true;
  }

  double zx, zy, zyaw;
  Eigen::Matrix3d L;
};

ceres::LossFunction* MakeLoss(const PoseGraphSolveOptions& options) {
  switch (options.loss) {
    case RobustLoss::kHuber: return new ceres::HuberLoss(options.loss_scale);
    case RobustLoss::kCauchy: return new ceres::CauchyLoss(options.loss_scale);
    case RobustLoss::kNone: break;
  }
  return nullptr;
}

}  // namespace

Eigen::Matrix3d SqrtInformationFromSigmas(double sigma_xy_m, double sigma_yaw_rad) {
  LS_CHECK(sigma_xy_m > 0.0 && sigma_yaw_rad > 0.0);
  return Eigen::Vector3d(1.0 / sigma_xy_m, 1.0 / sigma_xy_m, 1.0 / sigma_yaw_rad).asDiagonal();
}

std::size_t PoseGraph2D::AddVertex(const Pose2& initial, bool fixed) {
  poses_.emplace_back(initial.x(), initial.y(), initial.yaw());
  fixed_.push_back(fixed ? 1 : 0);
  return poses_.size() - 1;
}

void PoseGraph2D::AddEdge(const PoseGraphEdge& edge) {
  LS_CHECK(edge.from < poses_.size() && edge.to < poses_.size() && edge.from != edge.to);
  edges_.push_back(edge);
}

Pose2 PoseGraph2D::pose(std::size_t i) const {
  LS_CHECK(i < poses_.size());
  return Pose2(poses_[i].x(), poses_[i].y(), poses_[i].z());
}

void PoseGraph2D::SetPose(std::size_t i, const Pose2& pose) {
  LS_CHECK(i < poses_.size());
  poses_[i] = Eigen::Vector3d(pose.x(), pose.y(), pose.yaw());
}

double PoseGraph2D::EdgeError(const PoseGraphEdge& edge) const {
  const RelativePoseCost cost(edge.measurement, edge.sqrt_information);
  double r[3];
  cost(poses_[edge.from].data(), poses_[edge.to].data(), r);
  return std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
}

PoseGraphSolveSummary PoseGraph2D::Optimize(const PoseGraphSolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphSolveSummary out;
  ceres::Problem problem;
  for (Eigen::Vector3d& p : poses_) problem.AddParameterBlock(p.data(), 3);
  bool any_fixed = false;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (fixed_[i]) {
      problem.SetParameterBlockConstant(poses_[i].data());
      any_fixed = true;
    }
  }
  // The gauge: without a fixed vertex the first one is held.
  if (!any_fixed && !poses_.empty()) problem.SetParameterBlockConstant(poses_[0].data());
  for (const PoseGraphEdge& e : edges_) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 3, 3, 3>(
        new RelativePoseCost(e.measurement, e.sqrt_information));
    problem.AddResidualBlock(cost, e.robust ? MakeLoss(options) : nullptr, poses_[e.from].data(), poses_[e.to].data());
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(solver.sparse_linear_algebra_library_type)) {
    solver.linear_solver_type = ceres::DENSE_QR;
  }
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  for (Eigen::Vector3d& p : poses_) p.z() = NormalizeAngle(p.z());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.message = summary.BriefReport();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace locstudio
