#pragma once
// The report's plots as PlotSpecs (engine/plot): error over time and its
// CDF, the error at each ground-truth point in x, y and heading (as the VACF
// paper's Tables 4-7 tabulate them), and the health signals of each run
// (effective sample size, particle count, scan-match score, spread).

#include <string>
#include <vector>

#include "engine/project/session.h"
#include "engine/plot/plot_spec.h"

namespace locstudio {

struct NamedPlot {
  std::string stem;     // file name without extension ("ate_over_time")
  std::string section;  // "errors", "gt_points", "health"
  plots::PlotSpec spec;
};

// Null runs are skipped; plots without any data are left out.
std::vector<NamedPlot> BuildReportPlots(const Session& session, const std::vector<const PipelineRun*>& runs);

// Series colour of run i (the project's i-th pipeline entry; engine/plot/
// palette.h), the same as its trajectory in the map render.
plots::Color RunColor(std::size_t i);

}  // namespace locstudio
