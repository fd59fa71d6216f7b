#include "engine/mcl/likelihood_field_model.h"

#include <cmath>
#include <cstdint>

namespace locstudio {

LikelihoodFieldModel::LikelihoodFieldModel(const OccupancyGrid& grid, const LaserModelConfig& config)
    : config_(config),
      field_(grid, config.laser_likelihood_max_dist),
      origin_(grid.origin()),
      origin_cos_(std::cos(grid.origin().yaw())),
      origin_sin_(std::sin(grid.origin().yaw())),
      inv_resolution_(1.0 / grid.resolution()),
      width_(grid.width()),
      height_(grid.height()) {}

double LikelihoodFieldModel::BeamProbability(double d_m) const {
  const double s = config_.laser_sigma_hit;
  const double z_rand_mult = table_range_max_ > 0.0 ? 1.0 / table_range_max_ : 0.0;
  return config_.laser_z_hit * std::exp(-(d_m * d_m) / (2.0 * s * s)) + config_.laser_z_rand * z_rand_mult;
}

void LikelihoodFieldModel::BuildTable(double range_max) {
  table_range_max_ = range_max;
  const double far = BeamProbability(field_.max_distance());
  const auto stride = static_cast<std::size_t>(width_) + 2;
  pz3_.assign(stride * (static_cast<std::size_t>(height_) + 2), static_cast<float>(far * far * far));
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const double pz = BeamProbability(static_cast<double>(field_.AtCell(ix, iy)));
      pz3_[(static_cast<std::size_t>(iy) + 1) * stride + static_cast<std::size_t>(ix) + 1] =
          static_cast<float>(pz * pz * pz);
    }
  }
}

std::size_t LikelihoodFieldModel::SetScan(const LaserScan& scan) {
  beams_.Prepare(scan, config_.laser_min_range, config_.laser_max_range, config_.max_beams);
  if (beams_.range_max() > 0.0 && beams_.range_max() != table_range_max_) BuildTable(beams_.range_max());
  hit_x_.clear();
  hit_y_.clear();
  for (std::size_t b = 0; b < beams_.size(); ++b) {
    if (!beams_.hit()[b]) continue;  // nav2: max-range readings are skipped
    hit_x_.push_back(static_cast<float>(beams_.end_x()[b] * inv_resolution_));
    hit_y_.push_back(static_cast<float>(beams_.end_y()[b] * inv_resolution_));
  }
  hit_count_ = hit_x_.size();
  while (hit_x_.size() % kLanes != 0) {  // padding, never summed
    hit_x_.push_back(0.0f);
    hit_y_.push_back(0.0f);
  }
  index_.resize(hit_x_.size());
  return hit_count_;
}

double LikelihoodFieldModel::ScanScore(double x, double y, double yaw) const {
  const std::size_t n = hit_count_;
  if (n == 0) return 1.0;
  // T_grid_base = T_grid_map * T_map_base, translation in cell units, shifted
  // by the table's one-cell border.
  const double oc = origin_cos_, os = origin_sin_;
  const double rx = x - origin_.x(), ry = y - origin_.y();
  const auto px = static_cast<float>((oc * rx + os * ry) * inv_resolution_ + 1.0);
  const auto py = static_cast<float>((-os * rx + oc * ry) * inv_resolution_ + 1.0);
  const double th = yaw - origin_.yaw();
  const auto c = static_cast<float>(std::cos(th)), s = static_cast<float>(std::sin(th));
  // Clamp into [0, size + 1]: cells 0 and size + 1 are the border.
  const auto xmax = static_cast<float>(width_ + 1), ymax = static_cast<float>(height_ + 1);
  const std::size_t stride = static_cast<std::size_t>(width_) + 2;
  const float* __restrict ex = hit_x_.data();
  const float* __restrict ey = hit_y_.data();
  const float* table = pz3_.data();
  const auto istride = static_cast<std::int32_t>(stride);
  // Pass 1 (vectorizable, no memory dependence): table index of every
  // endpoint, over the hit arrays padded to a multiple of kLanes.
  std::int32_t* __restrict index = index_.data();
  const std::size_t padded = hit_x_.size();
  for (std::size_t k = 0; k < padded; k += kLanes) {
    for (std::size_t j = 0; j < kLanes; ++j) {  // fixed trip count: SIMD at -O2
      const std::size_t b = k + j;
      float fx = px + c * ex[b] - s * ey[b];
      float fy = py + s * ex[b] + c * ey[b];
      fx = fx > 0.0f ? fx : 0.0f;  // also maps NaN to the border
      fy = fy > 0.0f ? fy : 0.0f;
      fx = fx < xmax ? fx : xmax;
      fy = fy < ymax ? fy : ymax;
      index[b] = static_cast<std::int32_t>(fy) * istride + static_cast<std::int32_t>(fx);
    }
  }
  // Pass 2: the table reads.
  float sum = 0.0f;
  for (std::size_t b = 0; b < n; ++b) sum += table[index[b]];
  return 1.0 + static_cast<double>(sum);
}

double LikelihoodFieldModel::Likelihood(const Pose2& T_map_base) const {
  return ScanScore(T_map_base.x(), T_map_base.y(), T_map_base.yaw());
}

double LikelihoodFieldModel::Weigh(std::vector<PoseSample>& particles) const {
  double total = 0.0;
  for (auto& p : particles) {
    p.weight *= ScanScore(p.pose.x(), p.pose.y(), p.pose.yaw());
    total += p.weight;
  }
  return total;
}

}  // namespace locstudio
