#pragma once
// LogOddsGrid: occupancy grid mapping with known poses in log-odds form
// (Thrun, Burgard & Fox, Probabilistic Robotics, Table 9.1 with the inverse
// sensor model of Table 9.2, prior 0.5 so l0 = 0):
//
//   l(c) <- clamp(l(c) + logit(p_hit))   for the cell of a beam's endpoint,
//   l(c) <- clamp(l(c) + logit(p_miss))  for the cells the beam crosses
//                                         before it (Amanatides & Woo 1987).
//
// Within one scan each cell receives at most one update, and a hit wins over
// a miss (as Cartographer's RangeDataInserter does), so cells near the
// sensor that many beams cross are not cleared many times by one scan.
//
// Beams (readings r in the laser frame):
//  * r not finite, r <= 0 or r < range_min: ignored;
//  * r >= the scan's range_max ("no return"): clears free space along the
//    beam up to min(no_return_free_m, max_range_m) when no_return_free_m > 0,
//    else leaves the map untouched (a no-return may be glass or a black
//    surface as well as open space);
//  * r > max_range_m: truncated: free up to max_range_m, no hit
//    (gmapping's maxUrange);
//  * otherwise: free cells up to the endpoint, hit at the endpoint.
//
// The grid is axis-aligned: cell (0, 0) has its lower-left corner at
// origin_m in the map frame, as in OccupancyGrid (whose origin yaw is 0).
// It is also the submap layer of the scan matcher (engine/scanmatch), which
// grows it with GrowToContain as the robot moves.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/core/pose.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct LogOddsModel {
  double prob_hit = 0.7;    // p(occupied | endpoint in the cell)
  double prob_miss = 0.4;   // p(occupied | beam crossed the cell)
  double clamp_min = 0.12;  // probabilities are kept within [clamp_min, clamp_max]
  double clamp_max = 0.97;
  double max_range_m = 30.0;
  double no_return_free_m = 0.0;
};

// How log-odds become OccupancyGrid values.
struct OccupancyThresholds {
  double occupied = 0.65;    // p >= occupied -> 100
  double free = 0.196;       // p <= free -> 0
  int min_observations = 1;  // cells updated fewer times stay unknown (-1)
  bool trinary = true;       // false: percent values round(100 p) for known cells
};

class LogOddsGrid {
 public:
  LogOddsGrid() = default;
  LogOddsGrid(int width, int height, double resolution_m, const Eigen::Vector2d& origin_m, const LogOddsModel& model);

  // Box (map frame) holding the laser origin and every cell the scan would
  // update from T_map_base; nullopt when the scan updates nothing.
  static std::optional<Eigen::AlignedBox2d> ScanBounds(const LaserScan& scan, const Pose2& T_map_base,
                                                       const LogOddsModel& model);

  // Bayes update with one scan (cells outside the grid are skipped).
  void Integrate(const LaserScan& scan, const Pose2& T_map_base);

  // Enlarges the grid, keeping every cell's value, so that `box_m` plus
  // `padding_m` on each side fits. New cells are unknown. The origin stays on
  // the lattice of the old one. A grid without cells is created around the
  // box (origin snapped to a multiple of the resolution). False (grid
  // unchanged) when the result would exceed 2e8 cells or the box is not finite.
  bool GrowToContain(const Eigen::AlignedBox2d& box_m, double padding_m);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  const Eigen::Vector2d& origin() const { return origin_m_; }
  const LogOddsModel& model() const { return model_; }
  bool InBounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }

  float LogOdds(int ix, int iy) const { return log_odds_[Index(ix, iy)]; }
  double Probability(int ix, int iy) const;
  int Observations(int ix, int iy) const { return observations_[Index(ix, iy)]; }
  const std::vector<float>& log_odds() const { return log_odds_; }
  const std::vector<std::uint16_t>& observations() const { return observations_; }

  // Inclusive cell range [min, max] that scans have touched; empty (min > max)
  // before the first update.
  const Eigen::AlignedBox2i& touched_cells() const { return touched_; }
  std::size_t scans_integrated() const { return scans_integrated_; }

  OccupancyGrid ToOccupancyGrid(const OccupancyThresholds& thresholds = {}) const;

  // A copy cut to the touched cells (same lattice, values and observation
  // counts), without the per-scan update marks (4 of a cell's 10 bytes;
  // Integrate re-creates them): for keeping many finished submaps (SLAM).
  LogOddsGrid Cropped() const;

 private:
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  void ApplyHit(std::size_t index);
  void ApplyMiss(std::size_t index);
  // Misses along the segment from cell-coordinate point a to b (both end
  // cells included; cells this scan already updated are skipped).
  void TraceFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  LogOddsModel model_;
  float l_hit_ = 0.0f;
  float l_miss_ = 0.0f;
  float l_min_ = 0.0f;
  float l_max_ = 0.0f;
  std::vector<float> log_odds_;
  std::vector<std::uint16_t> observations_;
  std::vector<std::uint32_t> last_update_;  // id of the scan that last updated the cell
  std::uint32_t update_id_ = 0;
  Eigen::AlignedBox2i touched_;
  std::size_t scans_integrated_ = 0;
  std::vector<Eigen::Vector2d> scratch_ends_;  // per-scan, reused
  std::vector<std::uint8_t> scratch_hit_;
};

}  // namespace locstudio
