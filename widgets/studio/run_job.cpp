#include "widgets/studio/run_job.h"

#include <chrono>

#include "engine/core/config_io.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/pipeline_run.h"

namespace locstudio {

EvaluationConfig StudioEvaluationConfig() {
  EvaluationConfig config;
  config.align = "none";  // localization runs in the map frame
  config.max_difference_s = 0.06;
  return config;
}

void UpdateGtPointMetrics(RunRecord& record, const std::vector<GroundTruthPoint>& points) {
  record.metrics.gt_rmse_xy_m = std::numeric_limits<double>::quiet_NaN();
  record.metrics.gt_rmse_yaw_deg = std::numeric_limits<double>::quiet_NaN();
  if (record.evaluation) record.evaluation->gt_points.reset();
  if (!record.result || points.empty() || record.result->trajectory.empty()) return;
  auto gt = ComputeGtPointErrors(points, record.result->trajectory, StudioEvaluationConfig());
  if (!gt.ok()) return;
  record.metrics.gt_rmse_xy_m = gt->rmse_xy_m;
  record.metrics.gt_rmse_yaw_deg = gt->rmse_yaw_deg;
  if (record.evaluation) record.evaluation->gt_points = std::move(*gt);
}

Expected<RunRecord> ExecuteRun(const RunRequest& request, const ProgressFn& progress, const CancelToken& cancel) {
  const auto start = std::chrono::steady_clock::now();
  if (!request.log) return InvalidArgument("no log is open");
  const LocalizerRegistry registry = MakeDefaultRegistry();
  LS_ASSIGN_OR_RETURN(auto factory, registry.MakeFactory(request.pipeline));
  std::vector<ConfigView> views = factory->Parameters();
  for (const auto& a : request.assignments) LS_RETURN_IF_ERROR(ApplyOverride(a, views));
  if (registry.Find(request.pipeline)->needs_map && !request.map) {
    return InvalidArgument("pipeline '" + request.pipeline + "' needs a map");
  }
  LS_ASSIGN_OR_RETURN(auto localizer, factory->Create(request.map, request.seed));
  InitialPose initial = request.ground_truth.empty() ? InitialPose::Global()
                                                     : InitialPose::At(request.ground_truth[0].pose.ToPose2());
  if (!request.init.empty() && request.init != "gt") {
    LS_ASSIGN_OR_RETURN(initial, ParseInitialPose(request.init, request.ground_truth, request.pipeline + ".init"));
  }
  LS_ASSIGN_OR_RETURN(RunResult result, RunLocalizer(*request.log, *localizer, initial, RunOptions{}, progress, cancel));
  if (cancel.cancelled()) return Cancelled("run cancelled");

  RunRecord record;
  record.pipeline = request.pipeline;
  record.parameter_set = request.parameter_set;
  record.assignments = request.assignments;
  record.seed = request.seed;
  record.init = request.init;
  record.metrics.update_median_ms = result.timings.update_median_ms;
  result.trajectory.name = request.pipeline;
  auto shared = std::make_shared<const RunResult>(std::move(result));
  record.result = shared;
  if (!request.ground_truth.empty() && !shared->trajectory.empty()) {
    auto eval = Evaluate(request.ground_truth, shared->trajectory, StudioEvaluationConfig());
    if (eval.ok()) {
      record.metrics.ate_rmse_m = eval->ate.translation_m.rmse;
      record.metrics.ate_max_m = eval->ate.translation_m.max;
      record.evaluation = std::move(*eval);
    }
  }
  UpdateGtPointMetrics(record, request.gt_points);
  record.metrics.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

}  // namespace locstudio
