#pragma once
// The headline numbers of a pipeline run (accuracy and timing), as named
// metrics for metrics.json, the summary tables and the comparison with an
// older report.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/pipeline_run.h"

namespace locstudio {

struct Metric {
  std::string key;    // "ate_rmse_m"
  std::string label;  // "ATE RMSE"
  std::string unit;   // "m"
  double value = 0.0;
  bool lower_is_better = true;
  bool accuracy = true;  // false: timing (noisy; never a regression)
};

// ATE rmse/mean/max, RPE rmse, drift per 10 m, ATE rotation rmse, GT-point
// RMSE x/y/yaw/xy (when there are points), update median/p95, CPU s,
// real-time factor, poses; for visual runs the tracking health below.
std::vector<Metric> MetricsOf(const PipelineRun& run);

// The tracking health of a visual run (visual odometry, the VO+IMU EKF)
// from its per-frame diagnostics; nullopt for a run without them.
struct VisualHealth {
  std::size_t steps = 0;              // frames with visual diagnostics
  std::size_t failed = 0;             // frames whose motion is unknown
  std::size_t failure_stretches = 0;  // runs of consecutive failed frames
  double failed_pct = 0.0;
  double longest_failure_s = 0.0;  // from a stretch's first failed frame to the next tracked one
  double features_median = 0.0, matches_median = 0.0, inliers_median = 0.0, ransac_iterations_median = 0.0;
  std::size_t nis_updates = 0;
  double nis_mean = 0.0;
};
std::optional<VisualHealth> VisualHealthOf(const std::vector<StepDiagnostics>& steps);

// metrics.csv: "pipeline," + ToCsvTable's columns, one row per metric of
// each evaluated run (null runs and runs without evaluation are skipped);
// the pipeline name is quoted as RFC 4180 says when it needs it.
std::string MetricsCsv(const std::vector<const PipelineRun*>& runs);

struct PipelineMetrics {
  std::string pipeline;
  std::vector<Metric> metrics;
};

struct MetricDiff {
  std::string pipeline;
  std::string key;
  std::string unit;
  double old_value = 0.0;
  double new_value = 0.0;
  double delta = 0.0;      // new - old
  double delta_pct = 0.0;  // 100 * delta / |old| (0 when old is 0 and delta is 0)
  bool better = false;
  bool worse = false;
  bool accuracy = true;
};

struct Comparison {
  std::string old_dir;
  std::vector<MetricDiff> diffs;
  std::vector<std::string> only_old, only_new;  // pipelines in one report only
};

// metrics.json's "pipelines" object as text-free values: reads OLD/metrics.json.
Expected<std::vector<PipelineMetrics>> ReadMetricsJson(const std::string& path);
Comparison CompareMetrics(const std::vector<PipelineMetrics>& old_metrics,
                          const std::vector<PipelineMetrics>& new_metrics, const std::string& old_dir);
// Accuracy diffs worse by more than `pct` percent ("amcl ate_rmse_m: 0.12 -> 0.15 m (+25.0 %)").
std::vector<std::string> Regressions(const Comparison& comparison, double pct);
std::string ComparisonJson(const Comparison& comparison, double regression_pct);

}  // namespace locstudio
