#pragma once
// The HTML report of a project: runs (or reuses) every configured pipeline
// and writes into one folder
//   index.html     self-contained (inline CSS, images inlined as base64
//                  when report.embed_images, always also as files beside it;
//                  no script, no network)
//   map.png, map_<pipeline>.png   renders of the map with the trajectories
//                  and ground-truth points (engine/render, OSMesa)
//   error_map.png  the best run's position error binned over the map
//   map_change.png cells the scans consistently contradict (report.layers)
//   plots/*.png    error over time, error CDF, GT-point bars, health plots
//   metrics.json   headline metrics per pipeline + the full evaluation
//   metrics.csv, metrics.md, metrics.tex   the tables
//   manifest.json  input hashes, parameters, seeds, version, git id
//   runs/<name>/   trajectory.tum, diagnostics.csv, params.yaml, run.json, lost_track.csv,
//                  relocalizations.json (a relocalizing run)
//   relocalizations_<run>.csv, reloc_<run>_<i>.png, plots/reloc_judgement_<run>.png
//                  a relocalizing run's attempts and their explainer (report_reloc.h)
//   compare.json   with a comparison report (ReportRequest::compare_dir)
//   seeds.csv, seeds.md   the table over seeds (ReportRequest::seeds)

#include <memory>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/plot/plot_renderer.h"
#include "engine/project/session.h"

namespace locstudio {

struct SeedTable;  // engine/report/seed_table.h

struct ReportRequest {
  std::string out_dir;
  // A parameter set of param_sets.yaml beside the project (the studio's
  // sets) to run the pipelines with; empty = the project's own parameters.
  std::string param_set;
  std::string compare_dir;  // a previous report folder; empty = no comparison
  bool reuse = false;       // reuse runs in out_dir whose run key is unchanged
  // A comparison flags a regression when an accuracy metric got worse by
  // more than this percentage; < 0: 0 % (any worsening is listed, and
  // ReportSummary::regression only matters to callers that ask).
  double regression_pct = -1.0;
  // Also run every pipeline on the project's scenario simulated with each of
  // these seeds: the table over seeds of engine/report/seed_table.h
  // (seeds.csv, seeds.md, metrics.json "seed_table", a section of
  // index.html). Empty: none.
  std::vector<int> seeds;
  // The table over seeds already run (WriteProjectReport runs it before it
  // opens the report's session, so two simulated logs are never held at
  // once); null: WriteSessionReport runs `seeds` itself.
  std::shared_ptr<const SeedTable> seed_table;
};

struct ReportTimings {
  double open_s = 0.0;    // simulation/log + map
  double runs_s = 0.0;    // pipeline runs (or reading reused ones)
  double render_s = 0.0;  // map renders
  double plots_s = 0.0;
  double write_s = 0.0;  // tables, HTML, manifest
  double total_s = 0.0;
};

struct ReportSummary {
  std::string out_dir;
  std::string index_html;          // path of index.html
  std::vector<std::string> files;  // every file written, relative to out_dir
  std::size_t runs_executed = 0;
  std::size_t runs_reused = 0;
  std::size_t runs_kept = 0;  // results the session already held (WriteSessionReport), not run again
  bool compared = false;
  std::vector<std::string> regressions;  // accuracy metrics worse than regression_pct
  std::vector<std::string> lost_track;   // LostTrackSummary lines of every run
  ReportTimings timings;
};

// Loads the project (with request.param_set applied), opens its session
// (the mask beside the project applied) and writes the report. The plots
// are drawn by `plot_renderer` (locstudio-batch hands in Qt Charts'
// widgets/plots/qt_plot_renderer.h).
Expected<ReportSummary> WriteProjectReport(const std::string& project_path,
                                           std::shared_ptr<const LocalizerRegistry> registry,
                                           const plots::PlotRenderer& plot_renderer, const ReportRequest& request,
                                           const ProgressFn& progress = {}, const CancelToken& cancel = {});

// The same on an open session: a pipeline whose result the session holds
// (Session::Result, e.g. the studio's runs on a Session::Derive) is
// reported as it is, the others are run (or reused) and kept.
Expected<ReportSummary> WriteSessionReport(Session& session, const std::string& project_path,
                                           const plots::PlotRenderer& plot_renderer, const ReportRequest& request,
                                           const ProgressFn& progress = {}, const CancelToken& cancel = {});

}  // namespace locstudio
