#include "engine/eval/alignment.h"

#include <Eigen/SVD>
#include <cmath>
#include <string>

namespace locstudio {

namespace {

// Umeyama (1991), Eqs. (38)-(42), in D dimensions: R = U S V^T of the
// cross-covariance Sigma = 1/n sum (gt_i - mu_gt)(est_i - mu_est)^T, S = diag(1..1, sign);
// c = trace(D S) / sigma_est^2; t = mu_gt - c R mu_est.
template <int D>
struct Similarity {
  Eigen::Matrix<double, D, D> rotation;
  Eigen::Matrix<double, D, 1> translation;
  double scale = 1.0;
  double est_variance = 0.0;
};

template <int D>
Similarity<D> Umeyama(const std::vector<Eigen::Vector3d>& gt, const std::vector<Eigen::Vector3d>& est,
                      bool with_scale) {
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;
  const double n = static_cast<double>(gt.size());
  Vec mu_gt = Vec::Zero(), mu_est = Vec::Zero();
  for (std::size_t i = 0; i < gt.size(); ++i) {
    mu_gt += gt[i].template head<D>();
    mu_est += est[i].template head<D>();
  }
  mu_gt /= n;
  mu_est /= n;
  Mat sigma = Mat::Zero();
  double variance = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const Vec g = gt[i].template head<D>() - mu_gt;
    const Vec e = est[i].template head<D>() - mu_est;
    sigma += g * e.transpose();
    variance += e.squaredNorm();
  }
  sigma /= n;
  variance /= n;
  const Eigen::JacobiSVD<Mat> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec s = Vec::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(D - 1) = -1.0;
  Similarity<D> out;
  out.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  out.est_variance = variance;
  out.scale = with_scale ? svd.singularValues().dot(s) / variance : 1.0;
  out.translation = mu_gt - out.scale * out.rotation * mu_est;
  return out;
}

}  // namespace

Expected<AlignMode> ParseAlignMode(std::string_view text) {
  if (text == "se3") return AlignMode::kSE3;
  if (text == "sim3") return AlignMode::kSim3;
  if (text == "se2") return AlignMode::kSE2;
  if (text == "none") return AlignMode::kNone;
  return InvalidArgument("align: expected one of se3, sim3, se2, none, got '" + std::string(text) + "'");
}

const char* AlignModeName(AlignMode mode) {
  switch (mode) {
    case AlignMode::kSE3: return "se3";
    case AlignMode::kSim3: return "sim3";
    case AlignMode::kSE2: return "se2";
    case AlignMode::kNone: return "none";
  }
  return "none";
}

Expected<AlignmentResult> Align(const std::vector<Eigen::Vector3d>& gt, const std::vector<Eigen::Vector3d>& est,
                                AlignMode mode) {
  if (gt.size() != est.size()) {
    return InvalidArgument("alignment needs as many estimated as ground-truth positions, got " +
                           std::to_string(est.size()) + " and " + std::to_string(gt.size()));
  }
  if (gt.empty()) return InvalidArgument("alignment needs at least one position pair, got none");
  AlignmentResult result;
  result.points_used = gt.size();
  switch (mode) {
    case AlignMode::kNone: return result;
    case AlignMode::kSE3:
    case AlignMode::kSim3: {
      const Similarity<3> sim = Umeyama<3>(gt, est, mode == AlignMode::kSim3);
      if (mode == AlignMode::kSim3 && !(sim.est_variance > 0.0 && sim.scale > 0.0 && std::isfinite(sim.scale))) {
        return InvalidArgument("sim3 alignment needs estimated positions that are not all at one point");
      }
      result.T_gt_est = Pose3(Eigen::Quaterniond(sim.rotation), sim.translation);
      result.scale = sim.scale;
      return result;
    }
    case AlignMode::kSE2: {
      const Similarity<2> sim = Umeyama<2>(gt, est, false);
      const double yaw = std::atan2(sim.rotation(1, 0), sim.rotation(0, 0));
      result.T_gt_est = Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                              Eigen::Vector3d(sim.translation.x(), sim.translation.y(), 0.0));
      return result;
    }
  }
  return result;
}

AlignmentResult AlignFirstPose(const Pose3& gt0, const Pose3& est0, AlignMode mode) {
  AlignmentResult result;
  result.points_used = 1;
  switch (mode) {
    case AlignMode::kNone: break;
    case AlignMode::kSE3:
    case AlignMode::kSim3: result.T_gt_est = gt0 * est0.Inverse(); break;
    case AlignMode::kSE2: result.T_gt_est = Pose3::FromPose2(gt0.ToPose2() * est0.ToPose2().Inverse()); break;
  }
  return result;
}

Eigen::Vector3d ApplyAlignment(const AlignmentResult& a, const Eigen::Vector3d& p_est) {
  return a.scale * (a.T_gt_est.rotation() * p_est) + a.T_gt_est.translation();
}

Pose3 ApplyAlignment(const AlignmentResult& a, const Pose3& T_est) {
  return {a.T_gt_est.rotation() * T_est.rotation(), ApplyAlignment(a, T_est.translation())};
}

}  // namespace locstudio
