#include "widgets/studio/analysis_cache.h"

#include "engine/report/analysis_layers.h"
#include "engine/sensors/sensor_stream.h"

namespace locstudio {

const std::vector<RenderScene::CellLayer>& AnalysisLayerCache::Layers(const Workspace* ws, const OccupancyGrid* map,
                                                                      std::uint64_t map_version,
                                                                      const RunRecord* primary, bool error_map,
                                                                      bool map_changes) {
  const RunResult* run = primary != nullptr ? primary->result.get() : nullptr;
  const void* session = ws != nullptr ? ws->session.get() : nullptr;
  const void* log = ws != nullptr ? ws->log.get() : nullptr;
  if (valid_ && ws == ws_ && session == session_ && log == log_ && map == map_ && map_version == map_version_ &&
      run == run_ && error_map == error_map_ && map_changes == map_changes_) {
    return layers_;
  }
  ws_ = ws;
  session_ = session;
  log_ = log;
  map_ = map;
  map_version_ = map_version;
  run_ = run;
  error_map_ = error_map;
  map_changes_ = map_changes;
  valid_ = true;
  layers_.clear();
  problem_.clear();
  if (ws == nullptr || ws->session == nullptr || (!error_map && !map_changes)) return layers_;
  ++computations_;
  const Project& project = ws->session->project();
  if (error_map) {
    if (run == nullptr || ws->ground_truth().empty()) {
      problem_ = "error heat map: needs a run and ground truth";
    } else if (auto heat =
                   ErrorMapOf(ws->ground_truth(), run->trajectory, map, project.evaluation, project.report.error_map);
               heat.ok()) {
      layers_.push_back(ErrorHeatLayer(*heat, primary->pipeline + " #" + std::to_string(primary->id)));
    } else {
      problem_ = heat.status().message();
    }
  }
  if (map_changes && map != nullptr && ws->log != nullptr) {
    const auto stream = StreamOf(*ws->log);
    auto change = MapChangeOf(*stream, *map, ws->ground_truth(), run != nullptr ? &run->trajectory : nullptr,
                              project.report.map_change);
    if (!change.ok()) {
      problem_ = change.status().message();
    } else if (!*change) {
      problem_ = "map changes: need ground truth or a run to put the scans at";
    } else {
      layers_.push_back(MapChangeLayer(**change));
    }
  }
  return layers_;
}

}  // namespace locstudio
