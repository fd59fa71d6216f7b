// Session: the map (a map_server YAML, an .lsmap hybrid map, or built from
// the ground truth, by SLAM or from the simulated world), its mask and the
// ground-truth points, with the precedence session.h states.

#include <chrono>
#include <filesystem>

#include "engine/io/format.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/map_server.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/project/mask.h"
#include "engine/project/session.h"
#include "engine/mapping/slam/slam.h"
#include "maps/lsmap_file.h"

namespace locstudio {

Status Session::ReadMapFile(const ProgressFn& progress) {
  const std::string path = project_.Resolve(project_.map.file);
  ReportProgress(progress, 0.6, "reading map");
  info_.map_source = project_.map.file;
  if (!IsLsmapPath(path)) {
    LS_ASSIGN_OR_RETURN(OccupancyGrid grid, ReadMapServerMap(path));
    map_ = std::make_shared<const OccupancyGrid>(std::move(grid));
    return Status::Ok();
  }
  LS_ASSIGN_OR_RETURN(HybridMap hybrid, ReadLsmap(path));
  const OccupancyGrid* grid = hybrid.Grid(kLocalizationGrid);
  if (grid == nullptr) return InvalidArgument(path + ": the map has no '" + kLocalizationGrid + "' grid");
  map_ = std::make_shared<const OccupancyGrid>(*grid);
  hybrid_map_ = std::make_shared<const HybridMap>(std::move(hybrid));
  lsmap_ = hybrid_map_;
  return Status::Ok();
}

Status Session::BuildMapFromGroundTruth(const ProgressFn& progress) {
  if (ground_truth_.empty()) {
    return InvalidArgument("map.build: ground_truth: the log (" + info_.log_source + ") has no ground truth");
  }
  const auto t0 = std::chrono::steady_clock::now();
  LS_ASSIGN_OR_RETURN(GridMapResult built,
                      BuildGridMap(*source_, ground_truth_, project_.mapping, ProgressSlice(progress, 0.6, 0.95)));
  map_ = std::make_shared<const OccupancyGrid>(std::move(built.grid));
  info_.mapping_s = SecondsSince(t0);
  info_.map_source = "built from ground truth";
  return Status::Ok();
}

// Our LiDAR SLAM (engine/mapping/slam/slam.h, the project's `slam` section)
// gives the poses from the log's scans and odometry; the grid is built over
// them as for ground_truth.
Status Session::BuildMapFromSlam(const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  LS_RETURN_IF_ERROR(ValidateConfig(project_.slam, "slam"));
  LS_ASSIGN_OR_RETURN(const SlamResult slam, RunSlam(*source_, project_.slam, ProgressSlice(progress, 0.6, 0.8)));
  const Trajectory& poses = slam.trajectory;
  if (poses.empty()) return InvalidArgument("map.build: slam: no poses from SLAM for " + info_.log_source);
  LS_ASSIGN_OR_RETURN(GridMapResult built,
                      BuildGridMap(*source_, poses, project_.mapping, ProgressSlice(progress, 0.8, 0.95)));
  map_ = std::make_shared<const OccupancyGrid>(std::move(built.grid));
  info_.mapping_s = SecondsSince(t0);
  info_.map_source = "built by SLAM";
  return Status::Ok();
}

Status Session::LoadMap(const SessionOptions& options, const ProgressFn& progress, const CancelToken& cancel) {
  const ProjectMap& m = project_.map;
  if (!m.file.empty()) {
    LS_RETURN_IF_ERROR(ReadMapFile(progress));
  } else if (m.build == "world") {
    map_ = std::make_shared<const OccupancyGrid>(std::move(world_grid_));
    info_.map_source = "simulated world";
  } else if (m.build == "ground_truth") {
    LS_RETURN_IF_ERROR(BuildMapFromGroundTruth(progress));
  } else if (m.build == "slam") {
    LS_RETURN_IF_ERROR(BuildMapFromSlam(progress));
  }
  world_grid_ = OccupancyGrid();
  if (hybrid_map_ && !hybrid_map_->keyframes.empty()) info_.keyframe_source = project_.map.file;
  if (m.keyframes == "tour") LS_RETURN_IF_ERROR(BuildTourKeyframes(progress, cancel));
  run_map_ = map_;
  return ApplyMask(options);
}

Status Session::ApplyMask(const SessionOptions& options) {
  if (!map_) return Status::Ok();
  const std::string mask_path = project_.MaskPath();
  std::error_code ec;
  const bool project_mask = !project_.base_dir.empty() && std::filesystem::exists(mask_path, ec);
  if (!project_mask) {
    // The .lsmap's own mask (Validate checked its size); kept for the studio
    // even without read_mask, applied only with it.
    if (!hybrid_map_ || !hybrid_map_->annotations.mask) return Status::Ok();
    mask_ = std::make_shared<const OccupancyGrid>(*hybrid_map_->annotations.mask);
    info_.mask_from_map = true;
    info_.mask_source = project_.map.file + " (annotations)";
    info_.masked_cells = MaskedCellCount(*mask_);
    if (options.read_mask) run_map_ = std::make_shared<const OccupancyGrid>(MaskedMap(*map_, *mask_));
    return Status::Ok();
  }
  if (!options.read_mask) return Status::Ok();
  LS_ASSIGN_OR_RETURN(OccupancyGrid mask, ReadMask(mask_path, *map_));
  info_.mask_source = mask_path;
  info_.masked_cells = MaskedCellCount(mask);
  run_map_ = std::make_shared<const OccupancyGrid>(MaskedMap(*map_, mask));
  mask_ = std::make_shared<const OccupancyGrid>(std::move(mask));
  return Status::Ok();
}

Status Session::LoadGtPoints() {
  if (!project_.gt_points.file.empty()) {
    LS_ASSIGN_OR_RETURN(gt_points_, ReadGtPointsCsv(project_.Resolve(project_.gt_points.file)));
  } else if (project_.gt_points.every_s > 0) {
    gt_points_ = SampleGtPoints(ground_truth_, project_.gt_points.every_s, project_.gt_points.heading);
  } else if (hybrid_map_ && !hybrid_map_->annotations.gt_points.empty()) {
    gt_points_ = hybrid_map_->annotations.gt_points;
    info_.gt_points_from_map = true;
  }
  return Status::Ok();
}

}  // namespace locstudio
