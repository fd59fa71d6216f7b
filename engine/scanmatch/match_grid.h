#pragma once
// MatchGrid: what a scan is matched against, rasterized from a submap.
//
// Obstacles are the submap cells with occupancy probability above
// `occupied_prob`. Each carries a local surface model fitted to the
// obstacle cells within `normal_radius_m` (principal components, as for the
// point-to-line metric of Censi's PL-ICP, 2008):
//  * kLine: the cells lie along a line; point (centroid) and normal;
//  * kBlob: a compact cluster (a pillar, a corner); its centroid;
//  * kIsolated: fewer than 3 cells around; not trusted for refinement.
// Sparse hits on a wall seen at a grazing angle are dots on a line; a
// point-to-line residual against them carries no information along the
// wall, so a corridor stays degenerate instead of locking onto the dots.
//
// For every cell within max_distance_m of an obstacle: the distance to the
// nearest obstacle cell, the likelihood exp(-d^2 / (2 sigma^2)) of a beam
// endpoint there (the likelihood field of Probabilistic Robotics, Table 6.3,
// and the blurred lookup table of Olson's correlative matching, 2009,
// section III-B), and which obstacle that is. All three are stamped from a
// precomputed disc kernel around each obstacle (exact within the radius).
//
// The grid covers the submap's touched cells plus max_distance_m plus
// `padding_cells` of empty border, so the correlative search can shift
// points by up to padding_cells / 2 cells without bounds checks.
//
// Low-resolution levels for the branch-and-bound correlative search (Hess
// et al. 2016, "Real-time loop closure in 2D LIDAR SLAM", section V-C, the
// precomputation grids): level h holds, for every cell (x, y), the largest
// likelihood in the 2^h x 2^h block [x, x + 2^h) x [y, y + 2^h) (cells past
// the grid count 0), for h = 1 .. the first h with 2^h >= padding_cells + 1.
//
// The local surface of an obstacle is fitted when NearestObstacle first
// returns it (most obstacles of a large submap are never paired with a
// point); a MatchGrid is therefore not safe to query from several threads.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/mapping/log_odds_grid.h"

namespace locstudio {

struct MatchGridParams {
  double occupied_prob = 0.5;    // submap cells with p > this are obstacles
  double max_distance_m = 0.3;   // distances are truncated here
  double sigma_m = 0.05;         // width of the likelihood (and the refinement's residual sigma)
  double normal_radius_m = 0.3;  // neighbourhood of the surface fit
  int padding_cells = 0;         // not in the field table: set from the search window by the user of the grid

  bool operator==(const MatchGridParams&) const = default;
  static const FieldTable<MatchGridParams>& Fields();
  Status Validate() const { return Status::Ok(); }
};

class MatchGrid {
 public:
  enum class Surface : std::uint8_t { kIsolated = 0, kLine, kBlob };
  struct Obstacle {
    Eigen::Vector2d point;   // map frame: the local centroid (kLine, kBlob) or cell centre
    Eigen::Vector2d normal;  // unit normal (kLine only)
    Surface surface = Surface::kIsolated;
  };

  // Rebuilds from the submap, reusing memory. With `region_m` (map frame),
  // only the submap cells inside it are used (the part a scan can reach),
  // which keeps rebuilds cheap on large submaps.
  void Build(const LogOddsGrid& submap, const MatchGridParams& params, const Eigen::AlignedBox2d* region_m = nullptr);
  // The map-frame box of submap cells the last Build used (empty if none).
  const Eigen::AlignedBox2d& covered() const { return covered_m_; }

  bool empty() const { return width_ == 0 || height_ == 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  const Eigen::Vector2d& origin() const { return origin_m_; }  // lower-left corner of cell (0, 0), map frame
  const MatchGridParams& params() const { return params_; }
  std::size_t obstacles() const { return obstacles_.size(); }

  float LikelihoodCell(int ix, int iy) const { return likelihood_[Index(ix, iy)]; }
  float DistanceCell(int ix, int iy) const { return distance_[Index(ix, iy)]; }
  const float* likelihood_data() const { return likelihood_.data(); }
  // Levels above the likelihood (see the header comment); level 0 is the
  // likelihood itself.
  int max_level() const { return static_cast<int>(max_levels_.size()); }
  const float* MaxLevelData(int level) const {
    return level == 0 ? likelihood_.data() : max_levels_[static_cast<std::size_t>(level - 1)].data();
  }

  // Bilinear interpolation between cell centres at a map-frame point;
  // outside the grid: max_distance / 0 and a zero gradient. The gradient is
  // d value / d p_map (per metre).
  double Distance(const Eigen::Vector2d& p_map, Eigen::Vector2d* gradient = nullptr) const;
  double Likelihood(const Eigen::Vector2d& p_map) const;
  // The obstacle nearest to the cell containing p_map; nullptr when none is
  // within max_distance_m (or outside the grid).
  const Obstacle* NearestObstacle(const Eigen::Vector2d& p_map) const;

 private:
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  double Interpolate(const std::vector<float>& layer, double outside, const Eigen::Vector2d& p_map,
                     Eigen::Vector2d* gradient) const;
  void PrepareKernels(double resolution_m, const MatchGridParams& params);
  // Fits obstacle k's local surface from the obstacle cells around it.
  void FitSurface(std::size_t k) const;
  void BuildMaxLevels();

  struct KernelCell {
    int dx, dy;
    float distance, likelihood;
  };
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  MatchGridParams params_;
  Eigen::AlignedBox2d covered_m_;
  std::vector<float> distance_;
  std::vector<float> likelihood_;
  std::vector<std::int32_t> nearest_;            // obstacle index per cell, -1 = none
  mutable std::vector<Obstacle> obstacles_;      // surfaces fitted on first use
  mutable std::vector<std::uint8_t> fitted_;     // per obstacle
  std::vector<std::vector<float>> max_levels_;   // levels 1.. of the search
  std::vector<Eigen::Vector2i> obstacle_cells_;  // grid cell of each obstacle
  std::vector<KernelCell> kernel_;
  std::vector<Eigen::Vector2i> neighbourhood_;
  double kernel_resolution_ = 0.0;
  MatchGridParams kernel_params_;
};

}  // namespace locstudio
