#include "engine/mcl/likelihood_field_model.h"

#include "engine/mcl/endpoint_cells.h"

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>

namespace locstudio {

LikelihoodFieldModel::LikelihoodFieldModel(const OccupancyGrid& grid, const LaserModelConfig& config)
    : config_(config),
      field_(grid, config.laser_likelihood_max_dist),
      origin_(grid.origin()),
      origin_cos_(std::cos(grid.origin().yaw())),
      origin_sin_(std::sin(grid.origin().yaw())),
      inv_resolution_(1.0 / grid.resolution()),
      width_(grid.width()),
      height_(grid.height()) {
  prob_ = config.laser_model_type == LaserModelType::kLikelihoodFieldProb;
}

double LikelihoodFieldModel::BeamProbability(double d_m) const {
  const double s = config_.laser_sigma_hit;
  const double z_rand_mult = table_range_max_ > 0.0 ? 1.0 / table_range_max_ : 0.0;
  return config_.laser_z_hit * std::exp(-(d_m * d_m) / (2.0 * s * s)) + config_.laser_z_rand * z_rand_mult;
}

void LikelihoodFieldModel::BuildTable(double range_max) {
  table_range_max_ = range_max;
  auto value = [&](double d) {
    const double pz = BeamProbability(d);
    return static_cast<float>(prob_ ? std::log(std::max(pz, 1e-300)) : pz * pz * pz);
  };
  const auto stride = static_cast<std::size_t>(width_) + 2;
  const std::size_t cells = stride * (static_cast<std::size_t>(height_) + 2);
  pz3_.assign(cells, value(field_.max_distance()));
  const bool skip = prob_ && config_.do_beamskip;
  near_.assign(skip ? cells : 0, 0);
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const auto d = static_cast<double>(field_.AtCell(ix, iy));
      const std::size_t i = (static_cast<std::size_t>(iy) + 1) * stride + static_cast<std::size_t>(ix) + 1;
      pz3_[i] = value(d);
      if (skip) near_[i] = d < config_.beam_skip_distance ? 1 : 0;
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

void LikelihoodFieldModel::EndpointIndices(double x, double y, double yaw, std::int32_t* __restrict index) const {
  // T_grid_base = T_grid_map * T_map_base, translation in cell units, shifted
  // by the table's one-cell border.
  const double oc = origin_cos_, os = origin_sin_;
  const double rx = x - origin_.x(), ry = y - origin_.y();
  const auto px = static_cast<float>((oc * rx + os * ry) * inv_resolution_ + 1.0);
  const auto py = static_cast<float>((-os * rx + oc * ry) * inv_resolution_ + 1.0);
  const double th = yaw - origin_.yaw();
  const auto c = static_cast<float>(std::cos(th)), s = static_cast<float>(std::sin(th));
  EndpointCells(px, py, c, s, width_, height_, hit_x_.data(), hit_y_.data(), hit_x_.size(), index);
}

double LikelihoodFieldModel::ScanScore(double x, double y, double yaw) const {
  const std::size_t n = hit_count_;
  if (n == 0) return prob_ ? 0.0 : 1.0;
  std::int32_t* index = index_.data();
  EndpointIndices(x, y, yaw, index);
  const float* table = pz3_.data();
  float sum = 0.0f;
  for (std::size_t b = 0; b < n; ++b) sum += table[index[b]];
  return prob_ ? static_cast<double>(sum) : 1.0 + static_cast<double>(sum);
}

double LikelihoodFieldModel::Likelihood(const Pose2& T_map_base) const {
  const double score = ScanScore(T_map_base.x(), T_map_base.y(), T_map_base.yaw());
  return prob_ ? std::exp(score) : score;  // the product may underflow to 0 for many beams
}

double LikelihoodFieldModel::Weigh(std::vector<PoseSample>& particles) const {
  if (prob_) return WeighProb(particles);
  double total = 0.0;
  for (auto& p : particles) {
    p.weight *= ScanScore(p.pose.x(), p.pose.y(), p.pose.yaw());
    total += p.weight;
  }
  return total;
}

// Product model: weights *= prod pz = exp(sum log pz), rescaled by the best
// particle's product (a common factor, gone after normalization). Returns
// sum w * (prod pz)^(1/beams), the per-beam geometric mean likelihood, which
// does not underflow and is what AMCL's w_slow / w_fast average.
double LikelihoodFieldModel::WeighProb(std::vector<PoseSample>& particles) const {
  const std::size_t count = particles.size();
  const std::size_t n = hit_count_;
  if (count == 0) return 0.0;
  if (n == 0) {
    double total = 0.0;
    for (const auto& p : particles) total += p.weight;
    return total;
  }
  log_scores_.resize(count);
  std::size_t used = n;
  if (config_.do_beamskip && !near_.empty()) {
    // nav2 LikelihoodFieldModelProb: a beam is integrated when more than
    // beam_skip_threshold of the particles put its endpoint near a mapped
    // obstacle; if too few beams remain, the filter probably converged to a
    // wrong pose and every beam is integrated.
    const std::size_t padded = hit_x_.size();
    all_index_.resize(count * padded);
    agree_.assign(n, 0);
    for (std::size_t j = 0; j < count; ++j) {
      std::int32_t* index = all_index_.data() + j * padded;
      EndpointIndices(particles[j].pose.x(), particles[j].pose.y(), particles[j].pose.yaw(), index);
      for (std::size_t b = 0; b < n; ++b) agree_[b] += near_[static_cast<std::size_t>(index[b])];
    }
    std::size_t skipped = 0;
    const double need = config_.beam_skip_threshold * static_cast<double>(count);
    for (std::size_t b = 0; b < n; ++b) {
      if (static_cast<double>(agree_[b]) > need) {
        agree_[b] = 1;
      } else {
        agree_[b] = 0;
        ++skipped;
      }
    }
    const bool use_all = static_cast<double>(skipped) >= config_.beam_skip_error_threshold * static_cast<double>(n);
    if (use_all) std::fill(agree_.begin(), agree_.end(), 1);
    used = use_all ? n : n - skipped;
    const float* table = pz3_.data();
    for (std::size_t j = 0; j < count; ++j) {
      const std::int32_t* index = all_index_.data() + j * padded;
      float sum = 0.0f;
      for (std::size_t b = 0; b < n; ++b) sum += agree_[b] ? table[index[b]] : 0.0f;
      log_scores_[j] = static_cast<double>(sum);
    }
  } else {
    for (std::size_t j = 0; j < count; ++j) {
      log_scores_[j] = ScanScore(particles[j].pose.x(), particles[j].pose.y(), particles[j].pose.yaw());
    }
  }
  double best = -std::numeric_limits<double>::infinity();
  for (double v : log_scores_) best = std::max(best, v);
  const double per_beam = used > 0 ? 1.0 / static_cast<double>(used) : 0.0;
  double mean_likelihood = 0.0;
  for (std::size_t j = 0; j < count; ++j) {
    mean_likelihood += particles[j].weight * std::exp(log_scores_[j] * per_beam);
    particles[j].weight *= std::exp(log_scores_[j] - best);
  }
  return mean_likelihood;
}

}  // namespace locstudio
