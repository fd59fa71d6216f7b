#pragma once
// The batch tool's HTML report (engine/report) of the studio's current
// runs: File > Export report…. The report is written from the runs as they
// stand, not run again: a derived session (Session::Derive) carries one
// pipeline per run — named "<pipeline>-run<id>", or "<pipeline>-run<id>-seed<s>"
// for each seed of a run over seeds — with the run's own spec (the panel's
// values, seed and initial pose), its result, and its GT-point errors as
// the table shows them now (re-evaluated after point edits). The map drawn
// is the map as edited (with the mask applied to the runs' map), the GT
// points are the studio's. Qt-free; the plot renderer is the caller's.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/plot/plot_renderer.h"
#include "engine/report/report.h"

namespace locstudio {

class OccupancyGrid;
class Session;
struct RunRecord;
struct Workspace;

struct ReportExport {
  std::string out_dir;
  std::vector<const RunRecord*> runs;            // the runs to report; those without a result are left out
  std::shared_ptr<const OccupancyGrid> map;      // the map as edited; null: the session's
  std::shared_ptr<const OccupancyGrid> run_map;  // with the mask applied; null: `map`
  std::string map_revision = "original";         // MapDocument::revisionLabel of `map`
};

// The report's pipeline name of a run (a seed of a run over seeds: `seed`).
std::string ReportRunName(const RunRecord& record, std::uint64_t seed = 0);

// The derived session the report is written from, its results set: cheap
// (copies the runs, shares the log); call it where the records are safe to
// read (the GUI thread), then write the report anywhere.
Expected<std::unique_ptr<Session>> ReportSessionOf(const Workspace& ws, const ReportExport& request);

// ReportSessionOf, then WriteSessionReport into request.out_dir.
Expected<ReportSummary> ExportRunsReport(const Workspace& ws, const ReportExport& request,
                                         const plots::PlotRenderer& plot_renderer, const ProgressFn& progress = {},
                                         const CancelToken& cancel = {});

}  // namespace locstudio
