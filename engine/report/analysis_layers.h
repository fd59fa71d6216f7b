#pragma once
// The error heat map (engine/eval/error_map.h) and the map-change layer
// (engine/mapping/map_change.h) as RenderScene cell layers, with their
// legends: the report's images and the studio's map-view layers are both
// drawn from these, by engine/render.
//
// Colours: the heat map uses HeatColor (pale yellow = small error, dark red
// = the layer's largest); appeared cells (an obstacle the map lacks) are
// magenta, vanished ones (a mapped obstacle the scans pass through) teal,
// apart from the runs' palette, the ground truth's green and the errors' red.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/eval/error_map.h"
#include "engine/eval/evaluation.h"
#include "engine/mapping/map_change.h"
#include "engine/project/session.h"
#include "engine/render/render_scene.h"
#include "engine/sensors/image.h"

namespace locstudio {

inline constexpr std::uint32_t kAppearedRgb = 0xd01c8b;
inline constexpr std::uint32_t kVanishedRgb = 0x01857a;

// The heat map's bins coloured over [0, its largest value]; the legend
// names `run_name`, the statistic and the range.
RenderScene::CellLayer ErrorHeatLayer(const ErrorMap& map, const std::string& run_name);
// The changed cells, appeared and vanished, with their counts in the legend.
RenderScene::CellLayer MapChangeLayer(const MapChange& change);

// `estimate` against `ground_truth`, paired by stamp as the evaluation
// pairs them (`evaluation`'s max_difference_s and offset_s), binned on
// `grid`'s lattice (its origin; the map frame's origin without a grid).
Expected<ErrorMap> ErrorMapOf(const Trajectory& ground_truth, const Trajectory& estimate, const OccupancyGrid* grid,
                              const EvaluationConfig& evaluation, const ErrorMapConfig& config);

// The log's scans against `map`, each at the ground truth's pose when the
// log has ground truth (the world's changes, not the localizer's errors),
// else at `estimate`'s (nullopt when there is neither); an error when the
// log cannot be read.
Expected<std::optional<MapChange>> MapChangeOf(const LogSource& log, const OccupancyGrid& map,
                                               const Trajectory& ground_truth, const Trajectory* estimate,
                                               const MapChangeConfig& config);
// The same over a stream of the log (read to its end).
Expected<std::optional<MapChange>> MapChangeOf(SensorStream& stream, const OccupancyGrid& map,
                                               const Trajectory& ground_truth, const Trajectory* estimate,
                                               const MapChangeConfig& config);

// The report's layer images of a session's runs (null entries skipped):
//  * "error_map": the heat map of the run with the lowest ATE RMSE;
//  * "map_change": the log's changes against the session's map.
// Each only when it can be made (ground truth, a map).
struct LayerImage {
  std::string stem;  // the file's name without .png
  std::string caption;
  Image image;
};
Expected<std::vector<LayerImage>> RenderLayerImages(const Session& session, const std::vector<const PipelineRun*>& runs,
                                                    int width_px, int height_px);

}  // namespace locstudio
