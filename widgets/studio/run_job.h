#pragma once
// One localization run as the studio makes it. A request — the open
// session, the spec to run (the project's pipeline with the panel's values
// and seed), the studio's masked map snapshot and its GT points — goes to
// Session::Run, the engine's one run path; the record the runs table, the
// plots and the map show is a view of the PipelineRun it returns, with the
// GT-point errors re-evaluated when the user edits the points. Qt-free and
// synchronous; the RunManager calls ExecuteRun on a worker thread.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/eval/evaluation.h"
#include "engine/project/session.h"

namespace locstudio {

struct RunRequest {
  std::shared_ptr<const Session> session;
  PipelineSpec spec;                         // name, pipeline, params, seed, init
  std::string parameter_set = "project";     // name shown in the runs table
  std::vector<std::string> assignments;      // the spec's non-default values as "section.key=value" (tooltip)
  std::shared_ptr<const OccupancyGrid> map;  // the edited map with the mask applied; null: the session's
  std::vector<GroundTruthPoint> gt_points;   // the studio's points at the time of the request
  std::string map_revision = "original";     // which map edit the run uses (MapDocument::revisionLabel)
  int seed_group = 0;                        // > 0: one of a run over several seeds (RunManager::runSeeds)
};

// The figures the runs table shows (NaN when not available).
struct RunMetrics {
  double ate_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double ate_max_m = std::numeric_limits<double>::quiet_NaN();
  double gt_rmse_xy_m = std::numeric_limits<double>::quiet_NaN();
  double gt_rmse_yaw_deg = std::numeric_limits<double>::quiet_NaN();
  double update_median_ms = std::numeric_limits<double>::quiet_NaN();
  double wall_s = std::numeric_limits<double>::quiet_NaN();
  double lost_share = std::numeric_limits<double>::quiet_NaN();  // share of the run's time the track was lost
};

struct RunRecord {
  int id = 0;
  std::string pipeline;  // the project pipeline's name
  std::string parameter_set;
  std::vector<std::string> assignments;
  std::uint64_t seed = 1;
  std::string init;
  std::shared_ptr<const PipelineRun> run;        // what Session::Run returned
  std::shared_ptr<const RunResult> result;       // &run->run
  const EvaluationResult* evaluation = nullptr;  // run->evaluation (ATE, RPE), or null without ground truth
  // The errors at the studio's current GT points (re-evaluated when they are
  // edited; also on a log without ground truth).
  std::optional<GtPointsResult> gt_points;
  RunMetrics metrics;
  std::string error;  // a failed run: why (no run, no result)
  std::string map_revision = "original";
  // Every parameter as run, "section.key" -> value in field order (the runs
  // table's diff against its baseline, Compare runs).
  std::vector<std::pair<std::string, std::string>> params;
  // A run over several seeds (seed_group.h): its per-seed records; then
  // `metrics` are their means, `metrics_std` their standard deviations, and
  // run/result/evaluation are the first seed's (drawn on the map).
  std::vector<std::shared_ptr<RunRecord>> seed_runs;
  RunMetrics metrics_std;
  std::vector<std::string> seed_errors;  // seeds of the group that failed: "seed 4: why"
  bool isSeedGroup() const { return !seed_runs.empty(); }
};

// Session::Run on the request, and its record.
Expected<RunRecord> ExecuteRun(const RunRequest& request, const ProgressFn& progress, const CancelToken& cancel);

// The record of a run that failed: what was asked, and why it failed.
RunRecord FailedRecord(const RunRequest& request, const std::string& error);

// Re-evaluates a finished run at (new) GT points, judged as the session
// judges its runs; cheap. A run over seeds: each seed, then their mean.
void UpdateGtPointMetrics(RunRecord& record, const Session& session, const std::vector<GroundTruthPoint>& points);

}  // namespace locstudio
