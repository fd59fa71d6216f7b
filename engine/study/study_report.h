#pragma once
// `study report`: a study folder (RunStudy's or a merge's) written up as
//   OUT/index.html       self-contained: the Pareto fronts (the first
//                        objective against each other one), the front as a
//                        table, one-parameter sensitivity plots (mean and
//                        spread over seeds and the other parameters) for the
//                        study's metrics, heat maps of two-parameter grids,
//                        the best sets, the study's manifest
//   OUT/plots/*.png      the plots
//   OUT/pareto.csv       the front's points with their means
//   OUT/points.csv       every point's means and spreads
//   OUT/param_sets.yaml  the best sets (study_analysis.h) in the studio's
//                        param_sets.yaml format, for the study's first
//                        project: copy it beside that project.yaml (or
//                        merge its entries) and the studio lists them.
// Plots are drawn by the PlotRenderer the caller hands in, as the project
// report's are.

#include <string>

#include "engine/core/status.h"
#include "engine/pipeline/registry.h"
#include "engine/plot/plot_renderer.h"

namespace locstudio {

struct StudyReportSummary {
  std::string index_html;
  std::size_t points = 0;  // summarized (point, pipeline) pairs
  std::size_t rows = 0;
  std::size_t front = 0;
  std::size_t sets = 0;
};

Expected<StudyReportSummary> WriteStudyReport(const std::string& study_dir, const std::string& out_dir,
                                              const LocalizerRegistry& registry, const plots::PlotRenderer& renderer);

}  // namespace locstudio
