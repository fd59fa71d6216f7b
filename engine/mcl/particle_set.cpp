#include "engine/mcl/particle_set.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "engine/core/check.h"

namespace locstudio {

double NormalizeWeights(std::vector<PoseSample>& samples) {
  double sum = 0.0;
  for (const auto& s : samples) sum += s.weight;
  if (samples.empty()) return sum;
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    const double u = 1.0 / static_cast<double>(samples.size());
    for (auto& s : samples) s.weight = u;
    return sum;
  }
  const double inv = 1.0 / sum;
  for (auto& s : samples) s.weight *= inv;
  return sum;
}

double EffectiveSampleSize(const std::vector<PoseSample>& samples) {
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& s : samples) {
    sum += s.weight;
    sum_sq += s.weight * s.weight;
  }
  if (!(sum_sq > 0.0)) return 0.0;
  return sum * sum / sum_sq;  // equals 1 / sum(w^2) for normalized weights
}

void LowVarianceResample(const std::vector<PoseSample>& in, std::size_t count, Rng& rng, std::vector<PoseSample>* out,
                         bool keep_weights) {
  LS_CHECK(out != &in) << "LowVarianceResample: output aliases input";
  out->clear();
  if (in.empty() || count == 0) return;
  double total = 0.0;
  for (const auto& s : in) total += s.weight;
  const double w_out = 1.0 / static_cast<double>(count);
  if (!(total > 0.0) || !std::isfinite(total)) {
    // Degenerate weights: draw evenly.
    for (std::size_t m = 0; m < count; ++m) {
      const PoseSample& s = in[m * in.size() / count];
      out->push_back({s.pose, keep_weights ? s.weight : w_out});
    }
    return;
  }
  // Probabilistic Robotics Table 4.4, on unnormalized weights: the comb has
  // teeth at (r + m) * total / count.
  const double step = total / static_cast<double>(count);
  const double r = rng.Uniform(0.0, step);
  std::size_t i = 0;
  double c = in[0].weight;
  const std::size_t last = in.size() - 1;
  for (std::size_t m = 0; m < count; ++m) {
    const double u = r + static_cast<double>(m) * step;
    while (u >= c && i < last) c += in[++i].weight;
    out->push_back({in[i].pose, keep_weights ? in[i].weight : w_out});
  }
}

PoseStatistics ComputeStatistics(const std::vector<PoseSample>& samples) {
  PoseStatistics st;
  double sw = 0.0, sx = 0.0, sy = 0.0, ss = 0.0, sc = 0.0;
  for (const auto& p : samples) {
    sw += p.weight;
    sx += p.weight * p.pose.x();
    sy += p.weight * p.pose.y();
    ss += p.weight * std::sin(p.pose.yaw());
    sc += p.weight * std::cos(p.pose.yaw());
  }
  if (!(sw > 0.0)) return st;
  const double mx = sx / sw, my = sy / sw;
  const double myaw = std::atan2(ss, sc);
  st.mean = Pose2(mx, my, myaw);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : samples) {
    const Eigen::Vector3d d(p.pose.x() - mx, p.pose.y() - my, AngleDiff(p.pose.yaw(), myaw));
    cov += p.weight * d * d.transpose();
  }
  st.covariance = cov / sw;
  const Eigen::Matrix2d xy = st.covariance.topLeftCorner<2, 2>();
  // Largest eigenvalue of a symmetric 2x2 matrix in closed form.
  const double tr = xy.trace(), det = xy.determinant();
  const double lmax = 0.5 * tr + std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  st.spread_m = std::sqrt(std::max(0.0, lmax));
  st.spread_rad = std::sqrt(std::max(0.0, st.covariance(2, 2)));
  return st;
}

void SampleGaussianCloud(const Pose2& mean, const Eigen::Matrix3d& covariance, std::size_t count, Rng& rng,
                         std::vector<PoseSample>* out) {
  out->clear();
  if (count == 0) return;
  const Eigen::Matrix3d sym = 0.5 * (covariance + covariance.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sym);
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();  // sym = a a^T
  if (eig.info() == Eigen::Success && sym.allFinite()) {
    const Eigen::Vector3d sd = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    a = eig.eigenvectors() * sd.asDiagonal();
  }
  const double w = 1.0 / static_cast<double>(count);
  out->reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d z(rng.Gaussian(0.0, 1.0), rng.Gaussian(0.0, 1.0), rng.Gaussian(0.0, 1.0));
    const Eigen::Vector3d d = a * z;
    out->push_back({Pose2(mean.x() + d.x(), mean.y() + d.y(), mean.yaw() + d.z()), w});
  }
}

bool MotionExceeds(const Pose2& motion, double min_d, double min_a) {
  if (min_d <= 0.0 && min_a <= 0.0) return true;
  return motion.translation().norm() > min_d || std::abs(motion.yaw()) > min_a;
}

}  // namespace locstudio
