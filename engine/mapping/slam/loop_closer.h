#pragma once
// Loop-closure matching of a scan against a finished submap (Hess et al.
// 2016, "Real-time loop closure in 2D LIDAR SLAM", section V): the
// branch-and-bound correlative search (engine/scanmatch/
// correlative_scan_matcher.h) over a window around the pose the current
// estimate predicts in the submap's frame, then the point-to-line
// refinement (pose_refiner.h) from the search's best candidate; accepted when
// the mean likelihood of the points at the refined pose is at least
// min_score and the refinement stayed inside the window.
//
// Each finished submap's MatchGrid (with the padding the window needs) is
// built on its first match and kept in a least-recently-used cache of
// `cached_grids`, so a revisited area is matched without rebuilding.

#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/mapping/log_odds_grid.h"
#include "engine/mapping/slam/slam_config.h"
#include "engine/scanmatch/correlative_scan_matcher.h"
#include "engine/scanmatch/match_grid.h"

namespace locstudio {

struct LoopMatch {
  Pose2 T_submap_base;  // the scan's pose in the submap's grid frame
  double score = 0.0;   // mean likelihood at T_submap_base
};

class LoopCloser {
 public:
  LoopCloser(const LoopClosureParams& params, const MatchGridParams& match);

  // Keeps a copy cut to the submap's touched cells (LogOddsGrid::Cropped).
  void AddSubmap(std::size_t key, const LogOddsGrid& grid);
  bool has_submap(std::size_t key) const { return submaps_.count(key) != 0; }

  // nullopt when the submap is unknown, the search finds nothing above
  // min_score, or the refinement leaves the window or ends below min_score.
  std::optional<LoopMatch> Match(std::size_t key, const std::vector<Eigen::Vector2d>& points_base,
                                 const Pose2& predicted);

  std::size_t attempts() const { return attempts_; }
  std::size_t grids_built() const { return grids_built_; }

 private:
  const MatchGrid& Grid(std::size_t key);

  LoopClosureParams params_;
  MatchGridParams match_;
  std::map<std::size_t, LogOddsGrid> submaps_;
  std::list<std::pair<std::size_t, std::unique_ptr<MatchGrid>>> cache_;  // most recently used first
  CorrelativeScanMatcher matcher_;
  std::size_t attempts_ = 0;
  std::size_t grids_built_ = 0;
};

}  // namespace locstudio
