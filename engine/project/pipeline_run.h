#pragma once
// Running one pipeline over a loaded log and judging it: the orchestration
// the batch commands (localize, report) and the studio share. Pure with
// respect to its inputs: callable from any thread, concurrently, as long as
// the log, map and points outlive the call.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/eval/evaluation.h"
#include "engine/pipeline/lost_track.h"
#include "engine/pipeline/registry.h"
#include "engine/pipeline/runner.h"
#include "engine/project/project.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sensors/sensor_stream.h"
#include "maps/hybrid_map.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// "gt" (the first ground-truth pose; an error without ground truth),
// "global", "x,y,yaw" (metres, radians), or empty: gt when there is ground
// truth, else global. `what` prefixes error messages ("--init").
Expected<InitialPose> ParseInitialPose(const std::string& text, const Trajectory& gt, const std::string& what = "init");
// A given initial pose lies on the map, or within kInitialPoseMargin_m of
// it; without a map, within kMaxCoordinate_m of the origin. `what` prefixes
// the message ("--init").
inline constexpr double kInitialPoseMargin_m = 5.0;
inline constexpr double kMaxCoordinate_m = 1e5;
Status CheckInitialPoseInMap(const InitialPose& init, const OccupancyGrid* map, const std::string& what);
// "gt", "global" or "x,y,yaw" for an initial pose.
std::string InitialPoseText(const InitialPose& init);

// Applies `params` to `views` in order; a message names section.key (and
// `source`:line when the setting has a line).
Status ApplyParameters(const std::vector<ParamSetting>& params, std::vector<ConfigView>& views,
                       const std::string& source = "");

// Everything the inputs of a run are: what RunPipelineOnLog needs besides the spec.
struct RunInputs {
  const LogSource* log = nullptr;            // opened once for the run, once more for the lost-track check
  std::shared_ptr<const OccupancyGrid> map;  // may be null for pipelines that need none
  // The hybrid map the grid belongs to (its keyframe library), or null:
  // handed to Localizer::SetHybridMap; a pipeline with needs_keyframes
  // needs one with keyframes.
  std::shared_ptr<const HybridMap> hybrid_map;
  const Trajectory* ground_truth = nullptr;                  // may be null or empty: no evaluation
  const std::vector<GroundTruthPoint>* gt_points = nullptr;  // may be null or empty
  EvaluationConfig evaluation = Project::DefaultEvaluation();
  LostTrackConfig lost_track;
  RunOptions run_options;
};

struct PipelineRun {
  PipelineSpec spec;
  InitialPose initial;
  RunResult run;
  std::string params_yaml;                     // every parameter of the pipeline as run (section: {key: value})
  std::optional<EvaluationResult> evaluation;  // when there is ground truth and an estimate
  std::string evaluation_error;                // why there is no evaluation, when there is ground truth
  std::optional<LostTrackResult> lost_track;   // when there is a map and an estimate
};

// The lost stretches of `run` on the inputs' log and map (nullopt without
// a map or an estimate); an error when the log cannot be read.
Expected<std::optional<LostTrackResult>> LostTrackOf(const PipelineRun& run, const RunInputs& inputs);

// Builds the pipeline from `registry` with spec.params over its defaults,
// resets it at spec.init, replays the log (progress, cancel) and evaluates
// the trajectory against the ground truth (and GT points) when given.
// Session::Run's body: everything else runs pipelines through a Session.
Expected<PipelineRun> RunPipelineOnLog(const LocalizerRegistry& registry, const PipelineSpec& spec,
                                       const RunInputs& inputs, const ProgressFn& progress = {},
                                       const CancelToken& cancel = {});

// The effective parameter views of `spec` (defaults + spec.params) through
// a factory the caller keeps alive; for the studio's parameter panel.
Expected<std::unique_ptr<LocalizerFactory>> MakeConfiguredFactory(const LocalizerRegistry& registry,
                                                                  const PipelineSpec& spec,
                                                                  const std::string& source = "");

// "section.key=value" for every parameter of `spec` (defaults + spec.params)
// that differs from the pipeline's defaults, in field-table order.
Expected<std::vector<std::string>> NonDefaultAssignments(const LocalizerRegistry& registry, const PipelineSpec& spec);

// One spec per registry pipeline that needs no camera (named as the
// pipeline, seed 1, starting at the first ground-truth pose, or globally
// without ground truth): what a project that names no pipelines of its own
// runs. The camera pipelines (vo, vo_opencv_rgbd) are named explicitly, as
// not every log has a camera, and so are those that need keyframes
// (LocalizerEntry::needs_keyframes), as not every map has them.
std::vector<PipelineSpec> DefaultPipelines(const LocalizerRegistry& registry);

}  // namespace locstudio
