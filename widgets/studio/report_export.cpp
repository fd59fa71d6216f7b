#include "widgets/studio/report_export.h"

#include "engine/project/session.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

std::string ReportRunName(const RunRecord& record, std::uint64_t seed) {
  std::string name = record.pipeline + "-run" + std::to_string(record.id);
  if (seed > 0) name += "-seed" + std::to_string(seed);
  return name;
}

namespace {

// One reported pipeline: the run as it stands, renamed, with the GT-point
// errors the studio shows now.
struct Reported {
  PipelineSpec spec;
  std::shared_ptr<const PipelineRun> run;
};

void Add(const RunRecord& record, std::string name, std::vector<Reported>* out) {
  if (!record.run) return;
  auto run = std::make_shared<PipelineRun>(*record.run);
  run->spec.name = std::move(name);
  if (run->evaluation) run->evaluation->gt_points = record.gt_points;
  out->push_back({run->spec, std::move(run)});
}

}  // namespace

Expected<std::unique_ptr<Session>> ReportSessionOf(const Workspace& ws, const ReportExport& request) {
  if (!ws.session) return InvalidArgument("export report: no project open");
  std::vector<Reported> reported;
  for (const RunRecord* r : request.runs) {
    if (r == nullptr) continue;
    if (r->isSeedGroup()) {  // each seed, named by the group's row
      for (const auto& seed : r->seed_runs) Add(*seed, ReportRunName(*r, seed->seed), &reported);
    } else {
      Add(*r, ReportRunName(*r), &reported);
    }
  }
  if (reported.empty()) return InvalidArgument("export report: no finished run to report (run a pipeline first)");

  SessionDerivation d;
  for (const Reported& r : reported) d.pipelines.push_back(r.spec);
  d.map = request.map;
  d.run_map = request.run_map;
  d.gt_points = ws.gt_points;
  const std::string base_source = ws.session->info().map_source;
  if (request.map_revision != "original")
    d.map_source = base_source + ", edited in the studio (" + request.map_revision + ")";
  LS_ASSIGN_OR_RETURN(std::unique_ptr<Session> session, ws.session->Derive(std::move(d)));
  for (std::size_t i = 0; i < reported.size(); ++i) session->SetResult(i, reported[i].run);
  return session;
}

Expected<ReportSummary> ExportRunsReport(const Workspace& ws, const ReportExport& request,
                                         const plots::PlotRenderer& plot_renderer, const ProgressFn& progress,
                                         const CancelToken& cancel) {
  LS_ASSIGN_OR_RETURN(std::unique_ptr<Session> session, ReportSessionOf(ws, request));
  ReportRequest report;
  report.out_dir = request.out_dir;
  return WriteSessionReport(*session, ws.project_file, plot_renderer, report, progress, cancel);
}

}  // namespace locstudio
