#pragma once
// Real-time correlative scan matching (Olson 2009, "Real-time correlative
// scan matching", ICRA; as Cartographer's RealTimeCorrelativeScanMatcher2D
// uses it): an exhaustive search over a window of x, y, theta around a
// predicted pose, scoring each candidate by the mean likelihood of the scan
// points in a MatchGrid. Translations are whole cells, rotations steps of
// about one cell at the 90th-percentile point range. Each score is weighted
// by Cartographer's delta cost, exp(-(|dt| w_t + |dtheta| w_r)^2), so among
// equal scores (a corridor's along-axis) the candidate nearest the prediction
// wins.

#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/scanmatch/match_grid.h"

namespace locstudio {

struct CorrelativeSearchParams {
  double linear_window_m = 0.2;       // +- in x and y
  double angular_window_rad = 0.2;    // +- in theta
  double angular_step_rad = 0.0;      // 0 = from the scan's range
  double translation_cost_weight = 0.1;  // 1/m
  double rotation_cost_weight = 0.1;     // 1/rad
};

struct CorrelativeMatch {
  Pose2 T_map_base;
  double score = 0.0;           // mean likelihood of the points at the best candidate, [0, 1]
  double weighted_score = 0.0;  // score x delta cost weight (what was maximized)
  int candidates = 0;
};

// Cells the search shifts points by at most (MatchGrid padding must be
// at least twice this).
int CorrelativeWindowCells(const CorrelativeSearchParams& params, double resolution_m);

class CorrelativeScanMatcher {
 public:
  CorrelativeMatch Match(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points_base,
                         const Pose2& predicted, const CorrelativeSearchParams& params);

 private:
  std::vector<int> cells_;       // linear cell index at the window centre of the points inside
  std::vector<double> ranges_;   // scratch for the step
};

}  // namespace locstudio
