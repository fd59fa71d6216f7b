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
//
// The search is Cartographer's branch and bound (Hess et al. 2016, "Real-time
// loop closure in 2D LIDAR SLAM", section V, Algorithm 3) over the same
// candidates: a node is a 2^h x 2^h block of translations at one rotation;
// its bound is the mean of the MatchGrid's level-h block maxima at the
// points times the largest delta cost weight in the block; nodes whose bound
// cannot beat the best candidate found so far are skipped. The result is the
// exhaustive search's maximum (among equal maxima the first one the search
// reaches wins).

#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/scanmatch/match_grid.h"

namespace locstudio {

struct CorrelativeSearchParams {
  double linear_window_m = 0.2;          // +- in x and y
  double angular_window_rad = 0.2;       // +- in theta
  double angular_step_rad = 0.0;         // 0 = from the scan's range
  double translation_cost_weight = 0.1;  // 1/m
  double rotation_cost_weight = 0.1;     // 1/rad

  static const FieldTable<CorrelativeSearchParams>& Fields();
  Status Validate() const { return Status::Ok(); }
};

struct CorrelativeMatch {
  Pose2 T_map_base;
  double score = 0.0;           // mean likelihood of the points at the best candidate, [0, 1]
  double weighted_score = 0.0;  // score x delta cost weight (what was maximized)
  int candidates = 0;           // full-resolution candidates scored
};

// Cells the search shifts points by at most (MatchGrid padding must be
// at least twice this).
int CorrelativeWindowCells(const CorrelativeSearchParams& params, double resolution_m);

// The rotation step and count the search uses for these points: rotations
// k step, k = -count .. count. `ranges` is scratch.
struct CorrelativeRotations {
  double step = 0.0;
  int count = 0;
  double half_angle() const { return step * count; }
};
CorrelativeRotations CorrelativeSearchRotations(const std::vector<Eigen::Vector2d>& points_base,
                                                const CorrelativeSearchParams& params, double resolution_m,
                                                std::vector<double>* ranges);

class CorrelativeScanMatcher {
 public:
  CorrelativeMatch Match(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points_base, const Pose2& predicted,
                         const CorrelativeSearchParams& params);

 private:
  struct Rotation {
    double dtheta = 0.0;
    double rot_cost = 0.0;
    std::size_t begin = 0, end = 0;  // its points in cells_
  };
  struct Node {
    int rotation, dx0, dy0;
    double bound;
  };
  // Mean of the level's block maxima at the rotation's points shifted by
  // (dx0, dy0) cells (level 0: the candidate's score).
  double NodeScore(const MatchGrid& grid, const Rotation& rot, int level, int dx0, int dy0) const;
  // Upper bound of the weighted score of the candidates in the block.
  double NodeBound(const MatchGrid& grid, const Rotation& rot, int level, int dx0, int dy0,
                   const CorrelativeSearchParams& params) const;
  void Descend(const MatchGrid& grid, const Rotation& rot, int rotation, int level, int dx0, int dy0,
               const Pose2& predicted, const CorrelativeSearchParams& params, CorrelativeMatch* best);

  std::vector<int> cells_;  // linear cell index at the window centre of the points inside, per rotation
  std::vector<Rotation> rotations_;
  std::vector<Node> nodes_;     // top-level nodes, one per rotation
  std::vector<double> ranges_;  // scratch for the step
  int window_ = 0;              // w: candidates dx, dy in [-w, w]
  int width_ = 0;               // of the grid
  double resolution_ = 0.0;
  double inv_n_ = 0.0;
};

}  // namespace locstudio
