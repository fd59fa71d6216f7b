#include "engine/eval/alignment.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace locstudio {

namespace {

// Umeyama (1991), Eqs. (38)-(42), as Eigen::umeyama implements them: R = U S
// V^T of the cross-covariance of the centred point sets, S = diag(1..1,
// sign); c = trace(D S) / sigma_est^2; t = mu_gt - c R mu_est.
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
  const auto n = static_cast<Eigen::Index>(gt.size());
  // The positions as D x n column blocks of the 3 x n maps of the vectors.
  const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> gt_xyz(gt.front().data(), 3, n);
  const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> est_xyz(est.front().data(), 3, n);
  // Dynamic-size blocks: GCC 12 warns (stringop-overread, a false alarm)
  // inside Eigen::umeyama's fixed-size 2-D instantiation.
  const Eigen::MatrixXd src = est_xyz.topRows(D), dst = gt_xyz.topRows(D);
  const Eigen::MatrixXd T = Eigen::umeyama(src, dst, with_scale);
  Similarity<D> out;
  out.est_variance = (src.colwise() - src.rowwise().mean()).squaredNorm() / static_cast<double>(n);
  out.scale = with_scale ? T.topLeftCorner(D, D).col(0).norm() : 1.0;
  out.rotation = T.topLeftCorner(D, D) / out.scale;
  out.translation = T.topRightCorner(D, 1);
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
  if (gt.empty()) return DataError("alignment needs at least one position pair, got none");
  AlignmentResult result;
  result.points_used = gt.size();
  switch (mode) {
    case AlignMode::kNone: return result;
    case AlignMode::kSE3:
    case AlignMode::kSim3: {
      const Similarity<3> sim = Umeyama<3>(gt, est, mode == AlignMode::kSim3);
      if (mode == AlignMode::kSim3 && !(sim.est_variance > 0.0 && sim.scale > 0.0 && std::isfinite(sim.scale))) {
        return DataError("sim3 alignment needs estimated positions that are not all at one point");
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
