#pragma once
// The map view's analysis layers (Qt-free): the primary run's error heat
// map and the log's map changes against the edited map, as cell layers
// (engine/report/analysis_layers.h, the same code the report draws them
// with). Computed when asked for and kept until the run, the map edit or
// the flags change: a cursor move recomposes the scene but recomputes
// nothing (the map changes read the whole log once, a fraction of a second
// on the presets).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/render/render_scene.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

class AnalysisLayerCache {
 public:
  // The layers asked for (heat map of `primary`, map changes of the log
  // against `map`), in that order; an empty list when neither can be made.
  const std::vector<RenderScene::CellLayer>& Layers(const Workspace* ws, const OccupancyGrid* map,
                                                    std::uint64_t map_version, const RunRecord* primary, bool error_map,
                                                    bool map_changes);
  // Why the last layer asked for could not be made (empty: it could).
  const std::string& problem() const { return problem_; }
  int computations() const { return computations_; }

 private:
  const Workspace* ws_ = nullptr;
  const void* session_ = nullptr;
  const void* log_ = nullptr;
  const OccupancyGrid* map_ = nullptr;
  std::uint64_t map_version_ = 0;
  const RunResult* run_ = nullptr;
  bool error_map_ = false, map_changes_ = false;
  bool valid_ = false;
  std::vector<RenderScene::CellLayer> layers_;
  std::string problem_;
  int computations_ = 0;
};

}  // namespace locstudio
