// The error heat map and the map-change layer as cell layers, and the
// report's images of them.

#include "engine/report/analysis_layers.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/report/map_scene.h"
#include "engine/render/render_to_image.h"

namespace locstudio {

namespace {

std::string Metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}

// The run with the lowest ATE RMSE (an evaluation needs ground truth), or null.
const PipelineRun* BestRun(const std::vector<const PipelineRun*>& runs) {
  const PipelineRun* best = nullptr;
  for (const PipelineRun* r : runs) {
    if (r == nullptr || !r->evaluation || r->run.trajectory.empty()) continue;
    if (best == nullptr || r->evaluation->ate.translation_m.rmse < best->evaluation->ate.translation_m.rmse) best = r;
  }
  return best;
}

// The view framing the scene without its grid (the robot's surroundings,
// not the whole map), as the report's map.png.
Expected<Image> RenderFramed(RenderScene scene, int width_px, int height_px) {
  RenderScene content = scene;
  content.grid = nullptr;
  scene.view_2d = FitView2D(content, width_px, height_px, 40);
  scene.fit_view = false;
  return RenderToImage(scene, width_px, height_px);
}

// The heat map of `run`, as `stem`.png; nullopt when it has no pose pairs
// with the ground truth.
Expected<std::optional<LayerImage>> ErrorMapImage(const Session& session, const PipelineRun& run, bool best,
                                                  const std::string& stem, int width_px, int height_px) {
  const ReportOptions& report = session.project().report;
  auto map = ErrorMapOf(session.ground_truth(), run.run.trajectory, session.map().get(), session.project().evaluation,
                        report.error_map);
  if (!map.ok()) return std::optional<LayerImage>();  // no pose pairs: nothing to show
  MapSceneOptions o;
  o.layers.trajectories = false;
  o.layers.keyframes = false;
  o.title = session.project().name + ": where " + run.spec.name + " erred";
  RenderScene scene = BuildMapScene(session, {}, o);
  scene.cell_layers.push_back(ErrorHeatLayer(*map, run.spec.name));
  LS_ASSIGN_OR_RETURN(Image image, RenderFramed(std::move(scene), width_px, height_px));
  const std::string caption = "Error heat map of " + run.spec.name +
                              (best ? " (the run with the lowest ATE RMSE)" : std::string()) + ": the " +
                              map->statistic + " map-frame position error against the ground truth per " +
                              Metres(map->bin_m) + " bin the robot passed (largest " + Metres(map->max_value_m) +
                              "; the ramp's dark red is " + Metres(map->ramp_max_m) + ").";
  return std::optional<LayerImage>(LayerImage{stem, caption, std::move(image)});
}

// error_map.png for the best run; with report.error_map.runs = all, also
// error_map_<name>.png for every other run, in the project's order.
Status ErrorMapImages(const Session& session, const std::vector<const PipelineRun*>& runs, int width_px, int height_px,
                      std::vector<LayerImage>* out) {
  const PipelineRun* best = BestRun(runs);
  if (best == nullptr || session.ground_truth().empty()) return Status::Ok();
  LS_ASSIGN_OR_RETURN(auto heat, ErrorMapImage(session, *best, true, "error_map", width_px, height_px));
  if (heat) out->push_back(std::move(*heat));
  if (session.project().report.error_map.runs != "all") return Status::Ok();
  for (const PipelineRun* r : runs) {
    if (r == nullptr || r == best || r->run.trajectory.empty()) continue;
    LS_ASSIGN_OR_RETURN(auto other,
                        ErrorMapImage(session, *r, false, "error_map_" + r->spec.name, width_px, height_px));
    if (other) out->push_back(std::move(*other));
  }
  return Status::Ok();
}

Expected<std::optional<LayerImage>> MapChangeImage(const Session& session, const std::vector<const PipelineRun*>& runs,
                                                   int width_px, int height_px) {
  if (!session.map() || session.log_source() == nullptr) return std::optional<LayerImage>();
  // Without ground truth the scans go at the best run's estimate, else the first run's.
  const PipelineRun* pose_run = BestRun(runs);
  for (const PipelineRun* r : runs) {
    if (pose_run == nullptr && r != nullptr && !r->run.trajectory.empty()) pose_run = r;
  }
  const Trajectory* estimate = pose_run != nullptr ? &pose_run->run.trajectory : nullptr;
  LS_ASSIGN_OR_RETURN(const auto change, MapChangeOf(*session.log_source(), *session.map(), session.ground_truth(),
                                                     estimate, session.project().report.map_change));
  if (!change) return std::optional<LayerImage>();
  MapSceneOptions o;
  o.layers.gt_points = false;
  o.layers.keyframes = false;
  o.title = session.project().name + ": map changes";
  RenderScene scene = BuildMapScene(session, {}, o);
  for (auto& t : scene.trajectories) t.width_px = 1.5f;
  scene.cell_layers.push_back(MapChangeLayer(*change));
  LS_ASSIGN_OR_RETURN(Image image, RenderFramed(std::move(scene), width_px, height_px));
  const std::string poses =
      session.ground_truth().empty() ? "the estimate of " + pose_run->spec.name : std::string("the ground truth");
  const std::string caption =
      "Map changes: cells where the " + std::to_string(change->scans) + " scans, put at " + poses +
      ", consistently disagree with the map: " + std::to_string(change->appeared) +
      " appeared (obstacles the map lacks: closed doors, moved obstacles, people who stayed) and " +
      std::to_string(change->vanished) + " vanished (mapped obstacles the beams pass through: opened doors, " +
      "removed obstacles), of " + std::to_string(change->observed_cells) + " cells observed enough.";
  return std::optional<LayerImage>(LayerImage{"map_change", caption, std::move(image)});
}

}  // namespace

RenderScene::CellLayer ErrorHeatLayer(const ErrorMap& map, const std::string& run_name) {
  RenderScene::CellLayer layer;
  layer.name = "error heat map";
  layer.T_map_cells = map.T_map_bins;
  layer.cell_m = map.bin_m;
  const double top = map.ramp_max_m > 0.0 ? map.ramp_max_m : 1.0;
  layer.cells.reserve(map.bins.size());
  for (const ErrorMapBin& b : map.bins) layer.cells.push_back({b.ix, b.iy, HeatColor(b.value_m / top, 0.85f)});
  std::vector<Rgba> ramp;
  for (int i = 0; i < 5; ++i) ramp.push_back(HeatColor(i / 4.0));
  layer.legend.push_back(
      {run_name + ": " + map.statistic + " position error, 0 - " + Metres(map.ramp_max_m), std::move(ramp)});
  return layer;
}

RenderScene::CellLayer MapChangeLayer(const MapChange& change) {
  RenderScene::CellLayer layer;
  layer.name = "map changes";
  layer.T_map_cells = change.origin;
  layer.cell_m = change.resolution_m;
  layer.min_px = 4.0f;  // one changed cell of a long corridor's map stays in sight
  const Rgba appeared = Rgba::Hex(kAppearedRgb), vanished = Rgba::Hex(kVanishedRgb);
  layer.cells.reserve(change.cells.size());
  for (const MapChangeCell& c : change.cells) {
    layer.cells.push_back({c.ix, c.iy, c.kind == MapChangeKind::kAppeared ? appeared : vanished});
  }
  layer.legend.push_back({"appeared: not in the map (" + std::to_string(change.appeared) + " cells)", {appeared}});
  layer.legend.push_back({"vanished: not in the scans (" + std::to_string(change.vanished) + " cells)", {vanished}});
  return layer;
}

Expected<ErrorMap> ErrorMapOf(const Trajectory& ground_truth, const Trajectory& estimate, const OccupancyGrid* grid,
                              const EvaluationConfig& evaluation, const ErrorMapConfig& config) {
  const Pose2 T_map_bins = grid != nullptr ? grid->origin() : Pose2();
  return ComputeErrorMap(ground_truth, estimate, T_map_bins, config,
                         AssociationConfig{evaluation.max_difference_s, evaluation.offset_s});
}

Expected<std::optional<MapChange>> MapChangeOf(const LogSource& log, const OccupancyGrid& map,
                                               const Trajectory& ground_truth, const Trajectory* estimate,
                                               const MapChangeConfig& config) {
  LS_ASSIGN_OR_RETURN(auto stream, log.Open());
  return MapChangeOf(*stream, map, ground_truth, estimate, config);
}

Expected<std::optional<MapChange>> MapChangeOf(SensorStream& stream, const OccupancyGrid& map,
                                               const Trajectory& ground_truth, const Trajectory* estimate,
                                               const MapChangeConfig& config) {
  const Trajectory* poses = !ground_truth.empty() ? &ground_truth : estimate;
  if (poses == nullptr || poses->empty() || map.empty()) return std::optional<MapChange>();
  LS_ASSIGN_OR_RETURN(MapChange change, DetectMapChanges(stream, map, *poses, config));
  return std::optional<MapChange>(std::move(change));
}

Expected<std::vector<LayerImage>> RenderLayerImages(const Session& session, const std::vector<const PipelineRun*>& runs,
                                                    int width_px, int height_px) {
  std::vector<LayerImage> out;
  LS_RETURN_IF_ERROR(ErrorMapImages(session, runs, width_px, height_px, &out));
  LS_ASSIGN_OR_RETURN(auto change, MapChangeImage(session, runs, width_px, height_px));
  if (change) out.push_back(std::move(*change));
  return out;
}

}  // namespace locstudio
