#include "widgets/studio/run_job.h"

#include <chrono>

#include "widgets/studio/run_compare.h"
#include "widgets/studio/seed_group.h"

namespace locstudio {

void UpdateGtPointMetrics(RunRecord& record, const Session& session, const std::vector<GroundTruthPoint>& points) {
  if (record.isSeedGroup()) {
    for (const auto& seed_run : record.seed_runs) UpdateGtPointMetrics(*seed_run, session, points);
    SummarizeSeedRuns(record);
    record.gt_points = record.seed_runs.front()->gt_points;  // the error vectors of the seed on the map
    return;
  }
  record.gt_points.reset();
  record.metrics.gt_rmse_xy_m = std::numeric_limits<double>::quiet_NaN();
  record.metrics.gt_rmse_yaw_deg = std::numeric_limits<double>::quiet_NaN();
  if (!record.result || points.empty() || record.result->trajectory.empty()) return;
  auto gt = session.EvaluateGtPoints(record.result->trajectory, points);
  if (!gt.ok()) return;
  record.metrics.gt_rmse_xy_m = gt->rmse_xy_m;
  record.metrics.gt_rmse_yaw_deg = gt->rmse_yaw_deg;
  record.gt_points = std::move(*gt);
}

RunRecord FailedRecord(const RunRequest& request, const std::string& error) {
  RunRecord record;
  record.pipeline = request.spec.name;
  record.parameter_set = request.parameter_set;
  record.assignments = request.assignments;
  record.seed = request.spec.seed;
  record.init = request.spec.init;
  record.map_revision = request.map_revision;
  record.error = error;
  return record;
}

Expected<RunRecord> ExecuteRun(const RunRequest& request, const ProgressFn& progress, const CancelToken& cancel) {
  const auto start = std::chrono::steady_clock::now();
  if (!request.session) return InvalidArgument("no project is open");
  RunOverrides overrides;
  overrides.map = request.map;
  overrides.gt_points = &request.gt_points;
  overrides.keep_features = true;  // the camera dock draws them
  LS_ASSIGN_OR_RETURN(auto run, request.session->Run(request.spec, overrides, progress, cancel));
  if (cancel.cancelled()) return Cancelled("run cancelled");

  RunRecord record;
  record.pipeline = request.spec.name;
  record.parameter_set = request.parameter_set;
  record.assignments = request.assignments;
  record.seed = request.spec.seed;
  record.init = request.spec.init;
  record.map_revision = request.map_revision;
  if (auto params = EffectiveParameters(request.session->registry(), request.spec); params.ok())
    record.params = std::move(*params);
  record.run = run;
  record.result = std::shared_ptr<const RunResult>(run, &run->run);
  record.evaluation = run->evaluation ? &*run->evaluation : nullptr;
  if (record.evaluation) {
    record.metrics.ate_rmse_m = record.evaluation->ate.translation_m.rmse;
    record.metrics.ate_max_m = record.evaluation->ate.translation_m.max;
  }
  if (run->lost_track && run->lost_track->run_s > 0)
    record.metrics.lost_share = run->lost_track->lost_s / run->lost_track->run_s;
  UpdateGtPointMetrics(record, *request.session, request.gt_points);
  record.metrics.update_median_ms = run->run.timings.update_median_ms;
  record.metrics.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

}  // namespace locstudio
