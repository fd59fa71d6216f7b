#pragma once
// Trajectory accuracy metrics:
//  * ATE, absolute trajectory error, and RPE, relative pose error, as the
//    TUM RGB-D benchmark's evaluate_ate.py and evaluate_rpe.py compute them
//    (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems",
//    IROS 2012, Sec. VI);
//  * RMSE at pre-surveyed ground-truth points in x, y and heading (VACF
//    paper, Eq. (7), Tables 4-7);
//  * the MAX / MEAN / RMS / SSE tables of the RGB-TOF paper (Tables II-IV).
// Pure functions: trajectories in, named results out.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/eval/alignment.h"
#include "engine/eval/association.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

struct EvaluationConfig {
  std::string align = "se3";               // se3 | sim3 | se2 | none
  int align_first_n = 0;                   // 0: all pairs; 1: first pose only (origin); N: first N positions
  double max_difference_s = 0.02;          // association of gt and estimate stamps
  double offset_s = 0.0;                   // added to the estimate's stamps
  double rpe_delta = 1.0;                  // RPE pair distance, in rpe_delta_unit
  std::string rpe_delta_unit = "s";        // s: seconds | f: frames | m: metres travelled
  double gt_point_max_difference_s = 0.1;  // a GT point needs an estimated pose this close in time

  static const FieldTable<EvaluationConfig>& Fields();
  Status Validate() const;
};

// Statistics as numpy prints them in the TUM scripts: std is the population
// std, the median of an even count is the mean of the middle two.
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
  double sse = 0;  // sum of squares
};
ErrorStats ComputeStats(std::vector<double> values);

struct AteResult {
  std::size_t pairs = 0;
  AlignmentResult alignment;
  ErrorStats translation_m;
  ErrorStats rotation_deg;        // angle of gt_i^-1 * aligned est_i
  std::vector<Timestamp> stamps;  // gt stamp of each pair
  std::vector<double> errors_m;   // |aligned est_i - gt_i| per pair
};

struct RpeResult {
  std::size_t pairs = 0;
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<Timestamp> stamps;  // est stamp of the first pose of each pair
  std::vector<double> translation_errors_m;
  std::vector<double> rotation_errors_deg;
};

// Error of the estimate at one ground-truth point: est - gt.
struct GtPointError {
  std::string name;
  Timestamp stamp = 0;
  bool matched = false;  // an estimated pose was within gt_point_max_difference_s
  double dx_m = 0, dy_m = 0;
  double dyaw_deg = 0;  // wrapped to (-180, 180]; 0 when the point has no heading
  double est_x_m = 0, est_y_m = 0, est_yaw_rad = 0;
};

struct GtPointsResult {
  std::vector<GtPointError> points;
  std::size_t matched = 0;
  // Eq. (7) of the VACF paper over the matched points (yaw: those with a heading).
  double rmse_x_m = 0, rmse_y_m = 0, rmse_yaw_deg = 0;
  double rmse_xy_m = 0;  // sqrt(mean(dx^2 + dy^2))
};

// MAX / MEAN / RMS / SSE, as the RGB-TOF paper tabulates RPE translation errors.
struct ErrorTable {
  double max = 0, mean = 0, rms = 0, sse = 0;
  std::size_t count = 0;
  static ErrorTable FromStats(const ErrorStats& stats);
};
ErrorTable FromStats(const ErrorStats& stats);

// ATE: associate (max_difference_s, offset_s), align the estimate onto gt
// (align, align_first_n), error per pair = |aligned est - gt|.
Expected<AteResult> ComputeAte(const Trajectory& gt, const Trajectory& est, const EvaluationConfig& config);

// RPE with a fixed delta, as evaluate_rpe.py --fixed_delta:
//  s: j = the estimated pose with stamp closest to stamp_i + delta;
//  f: j = i + delta;
//  (for s and f, as in the script, a pair whose j is the last pose is dropped)
//  m: j = the first pose after i whose path length from i is >= delta.
// The gt poses are those closest in time to stamp_i and stamp_j (+ offset);
// a pair whose gt pose is farther than 2 x the median gt period is dropped.
// sim3 alignment: the estimate's relative translations are scaled by the
// ATE scale first.
Expected<RpeResult> ComputeRpe(const Trajectory& gt, const Trajectory& est, const EvaluationConfig& config);

// The estimate at each point's stamp (interpolated; the closest pose at the
// ends) against the point, in the common map frame (no alignment). Error
// when no point can be matched.
Expected<GtPointsResult> ComputeGtPointErrors(const std::vector<GroundTruthPoint>& points, const Trajectory& est,
                                              const EvaluationConfig& config);

struct EvaluationResult {
  std::string gt_name, est_name;
  EvaluationConfig config;
  AteResult ate;
  RpeResult rpe;
  ErrorTable rpe_table;  // of the RPE translation errors
  ErrorTable ate_table;  // of the ATE translation errors
  std::optional<GtPointsResult> gt_points;
  // Drift per 10 m: the RPE translation errors over every 10 m of travelled
  // path (rpe_delta_unit m), whatever rpe_delta says; count 0 when the run
  // covers less than 10 m.
  ErrorStats drift_10m_m;
};

Expected<EvaluationResult> Evaluate(const Trajectory& gt, const Trajectory& est, const EvaluationConfig& config,
                                    const std::vector<GroundTruthPoint>* gt_points = nullptr);

}  // namespace locstudio
