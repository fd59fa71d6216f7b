#include "engine/mapping/slam/loop_closer.h"

#include <cmath>

#include "engine/core/check.h"
#include "engine/scanmatch/pose_refiner.h"

namespace locstudio {

LoopCloser::LoopCloser(const LoopClosureParams& params, const MatchGridParams& match)
    : params_(params), match_(match) {}

void LoopCloser::AddSubmap(std::size_t key, const LogOddsGrid& grid) {
  submaps_.insert_or_assign(key, grid.Cropped());  // a few of these are kept per metre of travel
}

const MatchGrid& LoopCloser::Grid(std::size_t key) {
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->first != key) continue;
    cache_.splice(cache_.begin(), cache_, it);
    return *cache_.front().second;
  }
  const LogOddsGrid& submap = submaps_.at(key);
  std::unique_ptr<MatchGrid> grid;
  if (static_cast<int>(cache_.size()) >= params_.cached_grids && !cache_.empty()) {
    grid = std::move(cache_.back().second);  // reuse the oldest one's memory
    cache_.pop_back();
  } else {
    grid = std::make_unique<MatchGrid>();
  }
  MatchGridParams p = match_;
  p.padding_cells = 2 * CorrelativeWindowCells(params_.search, submap.resolution());
  grid->Build(submap, p);
  ++grids_built_;
  cache_.emplace_front(key, std::move(grid));
  return *cache_.front().second;
}

std::optional<LoopMatch> LoopCloser::Match(std::size_t key, const std::vector<Eigen::Vector2d>& points_base,
                                           const Pose2& predicted) {
  if (!has_submap(key) || points_base.empty()) return std::nullopt;
  ++attempts_;
  const MatchGrid& grid = Grid(key);
  if (grid.empty()) return std::nullopt;
  const CorrelativeMatch coarse = matcher_.Match(grid, points_base, predicted, params_.search);
  if (!(coarse.score >= params_.min_score)) return std::nullopt;
  const PoseRefineResult fine = RefinePose(grid, points_base, coarse.T_map_base, coarse.T_map_base, params_.refine);
  const Eigen::Vector2d jump = fine.T_map_base.translation() - predicted.translation();
  if (jump.cwiseAbs().maxCoeff() > params_.search.linear_window_m + 2.0 * grid.resolution() ||
      std::abs(AngleDiff(fine.T_map_base.yaw(), predicted.yaw())) > params_.search.angular_window_rad + 0.05) {
    return std::nullopt;
  }
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points_base) sum += grid.Likelihood(fine.T_map_base * p);
  const double score = sum / static_cast<double>(points_base.size());
  if (score < params_.min_score) return std::nullopt;
  return LoopMatch{fine.T_map_base, score};
}

}  // namespace locstudio
