#pragma once
// One localization run as the studio makes it: a request (pipeline,
// parameter values as section.key=value text, seed, map snapshot, log) in, a
// record (the RunResult, its evaluation against the log's ground truth and
// GT points, and what produced it) out. Qt-free and synchronous; the
// RunManager calls ExecuteRun on a worker thread.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/eval/evaluation.h"
#include "engine/pipeline/runner.h"
#include "engine/sensors/sensor_log.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct RunRequest {
  std::string pipeline;                      // registry name
  std::string parameter_set = "default";     // name shown in the runs table
  std::vector<std::string> assignments;      // "section.key=value", applied in order
  std::uint64_t seed = 1;
  std::string init;  // "" or "gt": the first ground-truth pose (global without); "global"; "x,y,yaw"
  std::shared_ptr<const SensorLog> log;
  std::shared_ptr<const OccupancyGrid> map;  // masked snapshot; may be null for lidar_odom
  Trajectory ground_truth;                   // empty: no evaluation
  std::vector<GroundTruthPoint> gt_points;
};

// The figures the runs table shows (NaN when not available).
struct RunMetrics {
  double ate_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double ate_max_m = std::numeric_limits<double>::quiet_NaN();
  double gt_rmse_xy_m = std::numeric_limits<double>::quiet_NaN();
  double gt_rmse_yaw_deg = std::numeric_limits<double>::quiet_NaN();
  double update_median_ms = std::numeric_limits<double>::quiet_NaN();
  double wall_s = std::numeric_limits<double>::quiet_NaN();
};

struct RunRecord {
  int id = 0;
  std::string pipeline;
  std::string parameter_set;
  std::vector<std::string> assignments;
  std::uint64_t seed = 1;
  std::string init;
  std::shared_ptr<const RunResult> result;
  std::optional<EvaluationResult> evaluation;
  RunMetrics metrics;
};

// Builds the factory, applies the assignments (an invalid one is an error
// naming it), runs the log and evaluates in the map frame (no alignment).
Expected<RunRecord> ExecuteRun(const RunRequest& request, const ProgressFn& progress, const CancelToken& cancel);

// Re-evaluates a finished run against (new) GT points; cheap.
void UpdateGtPointMetrics(RunRecord& record, const std::vector<GroundTruthPoint>& points);

// The evaluation settings the studio uses: map frame, no alignment.
EvaluationConfig StudioEvaluationConfig();

}  // namespace locstudio
