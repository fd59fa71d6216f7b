#pragma once
// What a study's rows say (the study report and the studio's study view):
//  * per point and pipeline, each metric's mean and spread over the runs
//    (every project and seed of the point);
//  * the Pareto front over the study's objectives: the points no other
//    point beats in one objective without losing in another (means);
//  * one-parameter sensitivity: a metric against one parameter, the other
//    parameters averaged out (the main effect): per distinct value, or per
//    quantile bin of the values when a range was sampled (random, lhs), the
//    mean and standard deviation over the runs;
//  * heat maps of a metric over two parameters of a grid (means over the
//    rest);
//  * the best points: the best of each objective and, with two or more,
//    the balanced one (the front's point nearest the ideal corner once each
//    objective is scaled to [0, 1] over the front), as parameter sets
//    (engine/project/parameter_sets.h) the studio loads.
// Failed runs and runs without a metric count in no mean; a point whose
// runs all lack an objective's metric is off the front.

#include <array>
#include <string>
#include <vector>

#include "engine/project/parameter_sets.h"
#include "engine/report/seed_table.h"
#include "engine/study/study_file.h"
#include "engine/study/study_rows.h"

namespace locstudio {

struct PointSummary {
  int point = 0;
  std::string pipeline;
  std::vector<std::pair<std::string, std::string>> params;
  std::map<std::string, Spread> metrics;  // by metric name, over the point's runs
  int runs = 0, failed = 0;

  double Mean(const std::string& metric) const;  // NaN without a value
};

// In point order, then the study's pipeline order.
std::vector<PointSummary> SummarizePoints(const Study& study, const std::vector<StudyRow>& rows);

// Indices into `points` of the front, ordered by the first objective; empty
// with fewer than one objective.
std::vector<std::size_t> ParetoFront(const std::vector<PointSummary>& points,
                                     const std::vector<StudyObjective>& objectives);

struct SensitivityCurve {
  std::string parameter, metric;
  bool binned = false;              // quantile bins of a sampled range; else one entry per value
  std::vector<std::string> labels;  // per entry: the value, or the bin's "low-high"
  std::vector<double> x;            // the value, or the bin's mean value (NaN for a text value)
  std::vector<Spread> y;            // the metric over the entry's runs
  // ... and its quartiles (25 %, median, 75 %, linear between order
  // statistics): the plot's line and band, robust to the few lost tracks
  // that drive a mean and its std far from the typical run.
  std::vector<std::array<double, 3>> quartiles;
};
SensitivityCurve Sensitivity(const Study& study, const std::vector<StudyRow>& rows, std::size_t parameter,
                             const std::string& metric, int bins = 8);

struct HeatMap {
  std::string x_parameter, y_parameter, metric;
  std::vector<std::string> xs, ys;         // the values, in the grid's order
  std::vector<std::vector<Spread>> cells;  // [y][x]
};
// The heat maps of a grid study: every pair of parameters (at most the
// first `max_pairs`), of `metric`. Empty unless the sampling is a grid.
std::vector<HeatMap> GridHeatMaps(const Study& study, const std::vector<StudyRow>& rows, const std::string& metric,
                                  std::size_t max_pairs = 6);

// Where a Pareto plot's axis of `metric` ends: the front's worst value
// with room around it (x3; +1 when it is not positive) or the points'
// median, whichever is larger; infinity when every point fits below twice
// that. A lost track metres off would otherwise squash a front of
// centimetres onto the axis; the plot draws the points beyond at its edge.
double FrontAxisEnd(const std::vector<PointSummary>& points, const std::vector<std::size_t>& front,
                    const std::string& metric);

struct BestPoint {
  std::string why;          // "best ate", "balanced (ate, cpu_per_update)"
  std::size_t summary = 0;  // index into the summaries
};
std::vector<BestPoint> BestPoints(const std::vector<PointSummary>& points, const std::vector<std::size_t>& front,
                                  const std::vector<StudyObjective>& objectives);

// A parameter set per best point, named "<study> <why> (point i)", for
// `project` (the study's first): a set replaces every pipeline's parameters
// and seed, so each pipeline keeps the project's own settings and seed, and
// the point's pipeline gets the point's values over them.
std::vector<ParameterSet> BestParameterSets(const Study& study, const Project& project,
                                            const std::vector<PointSummary>& points,
                                            const std::vector<BestPoint>& best);

}  // namespace locstudio
