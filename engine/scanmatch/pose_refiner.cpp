#include "engine/scanmatch/pose_refiner.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace locstudio {

namespace {

struct Linearization {
  double cost = 0.0;
  Eigen::Matrix3d H_scan = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int inliers = 0;
  double sum_sq = 0.0;
};

// Cost, Gauss-Newton Hessian and gradient at x (IRLS weights for Huber).
Linearization Linearize(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points, const Eigen::Vector3d& x,
                        const Eigen::Vector3d& x_prior, const Eigen::Vector3d& prior_info,
                        const PoseRefineParams& params) {
  Linearization lin;
  const double c = std::cos(x.z()), s = std::sin(x.z());
  const double sigma = grid.params().sigma_m;
  const double inv_var = 1.0 / (sigma * sigma);
  const double delta = params.huber_m;
  const double max_d = grid.params().max_distance_m;
  auto add = [&](double r, const Eigen::Vector3d& J) {
    const double a = std::abs(r);
    const double w = a <= delta ? 1.0 : delta / a;
    ++lin.inliers;
    lin.sum_sq += r * r;
    lin.cost += (a <= delta ? 0.5 * r * r : delta * (a - 0.5 * delta)) * inv_var;
    lin.H_scan.noalias() += (w * inv_var) * J * J.transpose();
    lin.b.noalias() += (w * inv_var * r) * J;
  };
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d q(c * p.x() - s * p.y() + x.x(), s * p.x() + c * p.y() + x.y());
    const MatchGrid::Obstacle* o = grid.NearestObstacle(q);
    if (o == nullptr || o->surface == MatchGrid::Surface::kIsolated) continue;
    const Eigen::Vector2d e = q - o->point;
    if (e.squaredNorm() > max_d * max_d) continue;  // outlier
    // d q / d x = [I | R'(theta) p].
    const Eigen::Vector2d dq_dtheta(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
    if (o->surface == MatchGrid::Surface::kLine) {
      const Eigen::Vector2d& n = o->normal;
      add(n.dot(e), Eigen::Vector3d(n.x(), n.y(), n.dot(dq_dtheta)));
    } else {  // point-to-point: two residuals
      add(e.x(), Eigen::Vector3d(1.0, 0.0, dq_dtheta.x()));
      add(e.y(), Eigen::Vector3d(0.0, 1.0, dq_dtheta.y()));
      --lin.inliers;  // one point
    }
  }
  Eigen::Vector3d r = x - x_prior;
  r.z() = AngleDiff(x.z(), x_prior.z());
  lin.cost += 0.5 * r.dot(prior_info.cwiseProduct(r));
  lin.H = lin.H_scan;
  lin.H.diagonal() += prior_info;
  lin.b += prior_info.cwiseProduct(r);
  return lin;
}

}  // namespace

const FieldTable<PoseRefineParams>& PoseRefineParams::Fields() {
  using C = PoseRefineParams;
  static const auto table =
      FieldTable<C>()
          .Int("max_iterations", &C::max_iterations, "", 0, 1000, "refinement iterations")
          .Double("huber", &C::huber_m, "m", 0.001, 10.0, "refinement residuals beyond this get linear cost")
          .Double("prior_translation_sigma", &C::prior_translation_sigma_m, "m", 1e-4, 100.0,
                  "standard deviation of the predicted position (per scan)")
          .Double("prior_rotation_sigma", &C::prior_rotation_sigma_rad, "rad", 1e-5, 10.0,
                  "standard deviation of the predicted heading (per scan)");
  return table;
}

PoseRefineResult RefinePose(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points_base,
                            const Pose2& initial, const Pose2& prior, const PoseRefineParams& params) {
  const Eigen::Vector3d x_prior(prior.x(), prior.y(), prior.yaw());
  const double st = params.prior_translation_sigma_m, sr = params.prior_rotation_sigma_rad;
  const Eigen::Vector3d prior_info(1.0 / (st * st), 1.0 / (st * st), 1.0 / (sr * sr));
  Eigen::Vector3d x(initial.x(), initial.y(), initial.yaw());
  Linearization lin = Linearize(grid, points_base, x, x_prior, prior_info, params);
  PoseRefineResult result;
  double lambda = 1e-3;
  for (int it = 0; it < params.max_iterations; ++it) {
    result.iterations = it + 1;
    Eigen::Matrix3d A = lin.H;
    A.diagonal() *= 1.0 + lambda;
    const Eigen::Vector3d step = -A.ldlt().solve(lin.b);
    if (!step.allFinite()) break;
    const Eigen::Vector3d x_new = x + step;
    Linearization lin_new = Linearize(grid, points_base, x_new, x_prior, prior_info, params);
    if (lin_new.cost <= lin.cost) {
      x = x_new;
      lin = lin_new;
      lambda = std::max(lambda * 0.1, 1e-9);
      if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-5) {
        result.converged = true;
        break;
      }
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) {  // no step lowers the cost: at a (local) minimum
        result.converged = true;
        break;
      }
    }
  }
  result.T_map_base = Pose2(x.x(), x.y(), x.z());
  result.information = lin.H;
  result.scan_information = lin.H_scan;
  result.inliers = lin.inliers;
  result.rms_residual_m = lin.inliers > 0 ? std::sqrt(lin.sum_sq / lin.inliers) : 0.0;
  return result;
}

Degeneracy AnalyzeDegeneracy(const Eigen::Matrix3d& H) {
  Eigen::Matrix2d S = H.topLeftCorner<2, 2>();
  if (H(2, 2) > 0.0) S -= H.topRightCorner<2, 1>() * H.bottomLeftCorner<1, 2>() / H(2, 2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(S);
  const Eigen::Vector2d ev = eig.eigenvalues();  // ascending
  Degeneracy d;
  d.ratio = ev(1) > 0.0 ? std::max(0.0, ev(0)) / ev(1) : 0.0;
  if (eig.info() == Eigen::Success && eig.eigenvectors().allFinite()) d.weak_direction = eig.eigenvectors().col(0);
  return d;
}

}  // namespace locstudio
