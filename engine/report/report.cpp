// The report of a project: run (or reuse), render, plot, tabulate, write.

#include "engine/report/report.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <optional>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/eval/eval_report.h"
#include "engine/io/image_io.h"
#include "engine/project/parameter_sets.h"
#include "engine/report/analysis_layers.h"
#include "engine/report/kidnap_table.h"
#include "engine/report/manifest.h"
#include "engine/report/map_scene.h"
#include "engine/report/octomap_render.h"
#include "engine/report/metrics.h"
#include "engine/report/report_html.h"
#include "engine/report/report_plots.h"
#include "engine/report/report_reloc.h"
#include "engine/report/run_store.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

class Writer {
 public:
  explicit Writer(std::string dir) : dir_(std::move(dir)) {}
  Status Write(const std::string& name, const std::string& content) {
    const fs::path path = fs::path(dir_) / name;
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) return IoError(path.parent_path().string() + ": cannot create folder: " + ec.message());
    LS_RETURN_IF_ERROR(WriteFileAtomic(path.string(), content));
    files_.push_back(name);
    return Status::Ok();
  }
  void Note(const std::string& name) { files_.push_back(name); }
  const std::vector<std::string>& files() const { return files_; }
  std::string Path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

 private:
  std::string dir_;
  std::vector<std::string> files_;
};

nlohmann::ordered_json MetricsJson(const Session& session, const std::vector<const PipelineRun*>& runs,
                                   const std::vector<PipelineMetrics>& metrics,
                                   const std::vector<std::string>& errors) {
  nlohmann::ordered_json j;
  j["project"] = session.project().name;
  j["log"] = session.info().log_source;
  j["map"] = session.info().map_source;
  if (!session.info().keyframe_source.empty()) j["keyframes"] = session.info().keyframe_source;
  j["gt_points"] = session.gt_points().size();
  j["pipelines"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PipelineSpec& spec = session.project().pipelines[i];
    nlohmann::ordered_json p{
        {"name", spec.name}, {"pipeline", spec.pipeline}, {"seed", spec.seed}, {"init", spec.init}};
    if (runs[i] == nullptr) {
      p["error"] = errors[i];
      p["metrics"] = nlohmann::ordered_json::object();
    } else {
      nlohmann::ordered_json m = nlohmann::ordered_json::object();
      for (const auto& metric : metrics[i].metrics) m[metric.key] = metric.value;
      p["metrics"] = m;
      if (runs[i]->evaluation) {
        p["evaluation"] = nlohmann::ordered_json::parse(ToJson(*runs[i]->evaluation));
      } else if (!runs[i]->evaluation_error.empty()) {
        p["evaluation_error"] = runs[i]->evaluation_error;
      }
    }
    j["pipelines"].push_back(p);
  }
  return j;
}

std::string ManifestJson(const Manifest& m, const Session& session, const std::vector<const PipelineRun*>& runs,
                         const std::vector<bool>& reused) {
  nlohmann::ordered_json j;
  j["program"] = {{"name", "locstudio"}, {"version", m.program_version}, {"git", m.git_id}};
  j["project"] = session.project().name;
  j["inputs"] = nlohmann::ordered_json::array();
  for (const auto& in : m.inputs) j["inputs"].push_back({{"role", in.role}, {"path", in.path}, {"sha256", in.sha256}});
  j["simulation"] = {{"seed", session.project().input.seed}, {"set", session.project().input.set}};
  j["map"] = {{"source", session.info().map_source}, {"cells_sha256", m.map_cells_sha256}};
  if (!session.info().mask_source.empty()) {
    j["map"]["mask"] = session.info().mask_source;
    j["map"]["masked_cells"] = session.info().masked_cells;
  }
  if (!m.param_set.empty()) j["param_set"] = m.param_set;
  j["inputs_key"] = m.inputs_key;
  j["pipelines"] = nlohmann::ordered_json::array();
  const auto& specs = session.project().pipelines;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    nlohmann::ordered_json p{{"name", specs[i].name},    {"pipeline", specs[i].pipeline},
                             {"seed", specs[i].seed},    {"init", specs[i].init},
                             {"run_key", m.run_keys[i]}, {"reused", static_cast<bool>(reused[i])}};
    nlohmann::ordered_json set = nlohmann::ordered_json::object();
    for (const auto& s : specs[i].params) set[s.section + "." + s.key] = s.value;
    p["params_set"] = set;
    if (runs[i] != nullptr) p["params"] = runs[i]->params_yaml;
    j["pipelines"].push_back(p);
  }
  return j.dump(2) + "\n";
}

// metrics.csv / .md / .tex: a summary table, then each run's full tables.
void Tables(const Session& session, const std::vector<const PipelineRun*>& runs,
            const std::vector<PipelineMetrics>& metrics, std::string* csv, std::string* md, std::string* tex) {
  *md = "# " + session.project().name + "\n\n| pipeline | metric | value | unit |\n|---|---|---|---|\n";
  *csv = MetricsCsv(runs);
  *tex = "% locstudio report of " + session.project().name + "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i] == nullptr) continue;
    const std::string& name = runs[i]->spec.name;
    for (const auto& m : metrics[i].metrics) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6g", m.value);
      *md += "| " + name + " | " + m.label + " | " + buf + " | " + m.unit + " |\n";
    }
    if (!runs[i]->evaluation) continue;
    *md += "\n## " + name + "\n\n" + ToMarkdownTable(*runs[i]->evaluation) + "\n";
    *tex += "\n% " + name + "\n" + ToLatexTable(*runs[i]->evaluation);
  }
}

// The pipelines' results: kept[i] is null when run i failed (errors[i]).
struct ReportRuns {
  std::vector<std::shared_ptr<const PipelineRun>> kept;
  std::vector<std::string> errors;
  std::vector<bool> reused;
  std::vector<const PipelineRun*> runs;  // kept[i].get()
  std::vector<PipelineMetrics> metrics;
};

// Every run's lost-track summary lines, in the project's pipeline order.
std::vector<std::string> LostTrackLines(const Project& project,
                                        const std::vector<std::shared_ptr<const PipelineRun>>& runs) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i] == nullptr || !runs[i]->lost_track) continue;
    for (auto& line : LostTrackSummary(project.pipelines[i].name, *runs[i]->lost_track)) {
      lines.push_back(std::move(line));
    }
  }
  return lines;
}

// The report is built in a staging folder that starts as a copy of the
// current report (so `--reuse` finds its runs and files the report does not
// rewrite stay) and is published with one rename at the end: a reader, and
// a report killed midway, sees the previous report or the new one.
Expected<std::unique_ptr<PublishedOutput>> PrepareOutputFolder(const ReportRequest& request) {
  if (request.out_dir.empty()) return InvalidArgument("report: no output folder given");
  return PublishedOutput::Begin(request.out_dir, PublishedOutput::Start::kCopyOfCurrent);
}

// Run i from out_dir/runs/<name> when its stored key matches; false when
// there is none or it does not load.
bool TryReuse(Session& session, std::size_t i, const std::string& run_dir, const std::string& run_key, ReportRuns& r) {
  const PipelineSpec& spec = session.project().pipelines[i];
  if (StoredRunKey(run_dir) != run_key) return false;
  auto loaded = LoadRun(run_dir, spec, session.Inputs());
  if (!loaded.ok()) return false;
  r.kept[i] = std::make_shared<PipelineRun>(std::move(*loaded));
  session.SetResult(i, r.kept[i]);
  r.reused[i] = true;
  return true;
}

// Every pipeline: reused when request.reuse and its stored key matches,
// else run and saved under runs/<name>. A failed run is an error row, not
// a failed report; cancelling is.
Expected<ReportRuns> RunOrReuse(Session& session, const Manifest& manifest, const ReportRequest& request,
                                Writer& writer, ReportSummary& summary, const ProgressFn& progress,
                                const CancelToken& cancel) {
  const std::size_t n = session.project().pipelines.size();
  ReportRuns r{std::vector<std::shared_ptr<const PipelineRun>>(n),
               std::vector<std::string>(n),
               std::vector<bool>(n, false),
               {},
               {}};
  for (std::size_t i = 0; i < n; ++i) {
    if (cancel.cancelled()) return Cancelled();
    const PipelineSpec& spec = session.project().pipelines[i];
    const std::string run_dir = writer.Path("runs/" + spec.name);
    std::shared_ptr<const PipelineRun> run = session.Result(i);
    if (run != nullptr) {
      ++summary.runs_kept;  // run by the caller (the studio's runs)
    } else if (request.reuse && TryReuse(session, i, run_dir, manifest.run_keys[i], r)) {
      ++summary.runs_reused;
      continue;
    } else {
      const double lo = static_cast<double>(i) / static_cast<double>(n);
      const double hi = static_cast<double>(i + 1) / static_cast<double>(n);
      ProgressFn sub;
      if (progress) sub = [&](double f, std::string_view) { progress(0.8 * (lo + (hi - lo) * f), spec.name); };
      auto executed = session.RunPipeline(i, sub, cancel);
      if (!executed.ok()) {
        if (executed.status().code() == StatusCode::kCancelled) return executed.status();
        r.errors[i] = executed.status().message();
        continue;
      }
      run = *executed;
      ++summary.runs_executed;
    }
    r.kept[i] = run;
    LS_RETURN_IF_ERROR(SaveRun(run_dir, *run, manifest.run_keys[i]));
    for (const char* f : {"trajectory.tum", "diagnostics.csv", "params.yaml", "run.json"}) {
      writer.Note("runs/" + spec.name + "/" + f);
    }
    if (run->lost_track) writer.Note("runs/" + spec.name + "/lost_track.csv");
    if (!run->run.relocalizations.empty()) writer.Note("runs/" + spec.name + "/relocalizations.json");
  }
  summary.lost_track = LostTrackLines(session.project(), r.kept);
  r.runs.resize(n);
  r.metrics.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.runs[i] = r.kept[i].get();
    r.metrics[i].pipeline = session.project().pipelines[i].name;
    if (r.runs[i] != nullptr) r.metrics[i].metrics = MetricsOf(*r.runs[i]);
  }
  return r;
}

HtmlReport HtmlFor(const Session& session, const ReportRuns& r, const Manifest& manifest,
                   const ReportRequest& request) {
  const Project& project = session.project();
  HtmlReport html;
  html.title = project.report.title.empty() ? project.name : project.report.title;
  html.session = &session;
  html.runs = r.runs;
  html.run_errors = r.errors;
  html.reused = r.reused;
  html.metrics = r.metrics;
  html.manifest = &manifest;
  html.embed_images = project.report.embed_images;
  html.generated = UtcNow();
  html.regression_pct = request.regression_pct < 0 ? 0.0 : request.regression_pct;
  return html;
}

// map.png: the map (with an .lsmap's keyframes) with the ground truth, every trajectory and the GT points.
Status RenderMaps(const Session& session, const ReportRuns& r, Writer& writer, HtmlReport& html) {
  if (!session.map() && session.ground_truth().empty()) return Status::Ok();
  const Project& project = session.project();
  MapSceneOptions o;
  o.title = project.name + ": ground truth and every run";
  LS_ASSIGN_OR_RETURN(Image map,
                      RenderMapImage(session, r.runs, o, project.report.map_width_px, project.report.map_height_px));
  const std::string file = "map.png";
  LS_RETURN_IF_ERROR(WritePng(writer.Path(file), map));
  writer.Note(file);
  const bool keyframes = session.hybrid_map() && !session.hybrid_map()->keyframes.empty();
  HtmlImage img{file,
                keyframes
                    ? "The map with its keyframes (orange camera glyphs at their poses), the ground truth "
                      "(green), every run's trajectory and the ground-truth points."
                    : "The map with the ground truth (green), every run's trajectory and the ground-truth points.",
                "map",
                "",
                map.width,
                map.height};
  if (html.embed_images) {
    LS_ASSIGN_OR_RETURN(img.png, ReadFileToString(writer.Path(file)));
  }
  html.images.push_back(std::move(img));
  return Status::Ok();
}

// octomap.png: an .lsmap's OctoMap in 3-D over the grid (nothing when the map has none).
Status RenderOctomap(const Session& session, Writer& writer, HtmlReport& html) {
  if (!session.hybrid_map()) return Status::Ok();
  const Project& project = session.project();
  LS_ASSIGN_OR_RETURN(auto octo, RenderOctomapImage(*session.hybrid_map(), project.name + ": OctoMap",
                                                    project.report.map_width_px, project.report.map_height_px));
  if (!octo) return Status::Ok();
  const std::string file = "octomap.png";
  LS_RETURN_IF_ERROR(WritePng(writer.Path(file), octo->image));
  writer.Note(file);
  HtmlImage img{file, octo->caption, "map", "", octo->image.width, octo->image.height};
  if (html.embed_images) {
    LS_ASSIGN_OR_RETURN(img.png, ReadFileToString(writer.Path(file)));
  }
  html.images.push_back(std::move(img));
  return Status::Ok();
}

// error_map.png and map_change.png (analysis_layers.h), unless report.layers is off.
Status RenderLayers(const Session& session, const ReportRuns& r, Writer& writer, HtmlReport& html) {
  const ReportOptions& options = session.project().report;
  if (!options.layers) return Status::Ok();
  LS_ASSIGN_OR_RETURN(auto images, RenderLayerImages(session, r.runs, options.map_width_px, options.map_height_px));
  for (LayerImage& layer : images) {
    const std::string file = layer.stem + ".png";
    LS_RETURN_IF_ERROR(WritePng(writer.Path(file), layer.image));
    writer.Note(file);
    HtmlImage img{file, layer.caption, "layers", "", layer.image.width, layer.image.height};
    if (html.embed_images) {
      LS_ASSIGN_OR_RETURN(img.png, ReadFileToString(writer.Path(file)));
    }
    html.images.push_back(std::move(img));
  }
  return Status::Ok();
}

// plots/<stem>.png, each drawn by the renderer the caller handed in.
Status DrawPlots(const Session& session, const ReportRuns& r, const plots::PlotRenderer& plot_renderer, Writer& writer,
                 HtmlReport& html) {
  const int pw = session.project().report.plot_width_px, ph = session.project().report.plot_height_px;
  std::vector<NamedPlot> plots = BuildReportPlots(session, r.runs);
  if (html.seeds != nullptr) {
    if (auto kidnaps = KidnapFigure(*html.seeds)) plots.push_back({"kidnaps", "seeds", std::move(*kidnaps)});
  }
  for (const NamedPlot& plot : plots) {
    const std::string file = "plots/" + plot.stem + ".png";
    LS_ASSIGN_OR_RETURN(std::string png, plot_renderer.RenderPng(plot.spec, pw, ph));
    LS_RETURN_IF_ERROR(writer.Write(file, png));
    html.images.push_back({file, plot.spec.title, plot.section, html.embed_images ? std::move(png) : "", pw, ph});
  }
  return Status::Ok();
}

// metrics.*, manifest.json, compare.json (with --compare) and index.html.
Status WriteDocuments(const Session& session, const ReportRuns& r, const Manifest& manifest,
                      const ReportRequest& request, Writer& writer, HtmlReport& html, ReportSummary& summary) {
  Comparison comparison;
  if (!request.compare_dir.empty()) {
    LS_ASSIGN_OR_RETURN(const auto old_metrics,
                        ReadMetricsJson((fs::path(request.compare_dir) / "metrics.json").string()));
    comparison = CompareMetrics(old_metrics, r.metrics, request.compare_dir);
    html.comparison = &comparison;
    summary.compared = true;
    summary.regressions = Regressions(comparison, html.regression_pct);
  }
  auto metrics_json = MetricsJson(session, r.runs, r.metrics, r.errors);
  if (html.seeds != nullptr) {
    metrics_json["seed_table"] = nlohmann::ordered_json::parse(SeedTableJson(*html.seeds));
    LS_RETURN_IF_ERROR(writer.Write("seeds.csv", SeedTableCsv(*html.seeds)));
    LS_RETURN_IF_ERROR(writer.Write("seeds.md", SeedTableMarkdown(*html.seeds)));
    if (!SummarizeKidnaps(*html.seeds).empty()) {
      metrics_json["kidnap_table"] = nlohmann::ordered_json::parse(KidnapTableJson(*html.seeds));
      LS_RETURN_IF_ERROR(writer.Write("kidnaps.csv", KidnapTableCsv(*html.seeds)));
      LS_RETURN_IF_ERROR(writer.Write("kidnaps.md", KidnapTableMarkdown(*html.seeds)));
    }
  }
  LS_RETURN_IF_ERROR(writer.Write("metrics.json", metrics_json.dump(2) + "\n"));
  std::string csv, md, tex;
  Tables(session, r.runs, r.metrics, &csv, &md, &tex);
  LS_RETURN_IF_ERROR(writer.Write("metrics.csv", csv));
  LS_RETURN_IF_ERROR(writer.Write("metrics.md", md));
  LS_RETURN_IF_ERROR(writer.Write("metrics.tex", tex));
  LS_RETURN_IF_ERROR(writer.Write("manifest.json", ManifestJson(manifest, session, r.runs, r.reused)));
  if (summary.compared) {
    LS_RETURN_IF_ERROR(writer.Write("compare.json", ComparisonJson(comparison, request.regression_pct)));
  }
  const Status index = writer.Write("index.html", BuildIndexHtml(html));
  html.comparison = nullptr;  // `comparison` ends here
  return index;
}

}  // namespace

Expected<ReportSummary> WriteSessionReport(Session& session, const std::string& project_path,
                                           const plots::PlotRenderer& plot_renderer, const ReportRequest& request,
                                           const ProgressFn& progress, const CancelToken& cancel) {
  // 1. The output folder (staged); 2. the manifest (input hashes, run keys);
  // 3. the runs, reused or executed, and their metrics; 4. the map renders
  // (map, OctoMap, error heat map, map changes);
  // 5. the plots; 6. tables, manifest, comparison and index.html; 7. publish.
  const auto t_total = Clock::now();
  LS_ASSIGN_OR_RETURN(const std::unique_ptr<PublishedOutput> output, PrepareOutputFolder(request));
  ReportSummary summary;
  summary.out_dir = request.out_dir;
  Writer writer(output->staging());
  LS_ASSIGN_OR_RETURN(Manifest manifest, BuildManifest(project_path, session));
  manifest.param_set = request.param_set;

  auto t = Clock::now();
  LS_ASSIGN_OR_RETURN(const ReportRuns runs, RunOrReuse(session, manifest, request, writer, summary, progress, cancel));
  std::shared_ptr<const SeedTable> seeds = request.seed_table;
  if (!seeds && !request.seeds.empty()) {
    ProgressFn seed_progress;
    if (progress) seed_progress = [&](double f, std::string_view stage) { progress(0.5 + 0.3 * f, stage); };
    LS_ASSIGN_OR_RETURN(SeedTable table, RunSeedTable(session.project(), session.shared_registry(), request.seeds,
                                                      seed_progress, cancel));
    seeds = std::make_shared<const SeedTable>(std::move(table));
  }
  summary.timings.runs_s = Since(t);
  HtmlReport html = HtmlFor(session, runs, manifest, request);
  html.seeds = seeds.get();

  ReportProgress(progress, 0.82, "rendering maps");
  t = Clock::now();
  LS_RETURN_IF_ERROR(RenderMaps(session, runs, writer, html));
  LS_RETURN_IF_ERROR(RenderOctomap(session, writer, html));
  LS_RETURN_IF_ERROR(RenderLayers(session, runs, writer, html));
  summary.timings.render_s = Since(t);

  ReportProgress(progress, 0.9, "plotting");
  t = Clock::now();
  LS_RETURN_IF_ERROR(DrawPlots(session, runs, plot_renderer, writer, html));
  LS_ASSIGN_OR_RETURN(html.reloc_html, BuildRelocSection(session, runs.runs, plot_renderer, html.embed_images,
                                                         [&](const std::string& name, const std::string& bytes) {
                                                           return writer.Write(name, bytes);
                                                         }));
  summary.timings.plots_s = Since(t);

  ReportProgress(progress, 0.97, "writing");
  t = Clock::now();
  LS_RETURN_IF_ERROR(WriteDocuments(session, runs, manifest, request, writer, html, summary));
  LS_RETURN_IF_ERROR(output->Publish());
  summary.timings.write_s = Since(t);
  summary.index_html = (fs::path(request.out_dir) / "index.html").string();
  summary.files = writer.files();
  summary.timings.total_s = Since(t_total);
  ReportProgress(progress, 1.0, "done");
  return summary;
}

Expected<ReportSummary> WriteProjectReport(const std::string& project_path,
                                           std::shared_ptr<const LocalizerRegistry> registry,
                                           const plots::PlotRenderer& plot_renderer, const ReportRequest& request,
                                           const ProgressFn& progress, const CancelToken& cancel) {
  const auto t0 = Clock::now();
  LS_ASSIGN_OR_RETURN(Project project, Project::Load(project_path, *registry));
  // A project without pipelines is a studio's start; a report of one would be empty.
  if (project.pipelines.empty()) {
    return ParseError(project_path, project.lines.pipelines,
                      "pipelines: the report needs at least one pipeline, got none");
  }
  if (!request.param_set.empty()) {
    LS_RETURN_IF_ERROR(ApplyParameterSetFromFile(request.param_set, *registry, &project));
  }
  // The table over seeds first: each seed's session (a simulated camera log
  // is held in memory) is gone before the report's own opens.
  ReportRequest with_table = request;
  if (!request.seeds.empty() && !request.seed_table) {
    ProgressFn seed_progress;
    if (progress) seed_progress = [&](double f, std::string_view stage) { progress(0.6 * f, stage); };
    LS_ASSIGN_OR_RETURN(SeedTable table, RunSeedTable(project, registry, request.seeds, seed_progress, cancel));
    with_table.seed_table = std::make_shared<const SeedTable>(std::move(table));
  }
  const double lo = with_table.seed_table && !request.seed_table ? 0.6 : 0.0;
  ProgressFn open_progress;
  if (progress) open_progress = [&](double f, std::string_view stage) { progress(lo + 0.1 * (1 - lo) * f, stage); };
  LS_ASSIGN_OR_RETURN(auto session, Session::Open(std::move(project), std::move(registry), {.stream_log = true},
                                                  open_progress, cancel));
  // Every run's start on the map before any runs: a report of a run that
  // cannot start would say nothing.
  for (const auto& spec : session->project().pipelines) {
    const std::string what = project_path + ": pipelines." + spec.name + ".init";
    LS_ASSIGN_OR_RETURN(const InitialPose init, ParseInitialPose(spec.init, session->ground_truth(), what));
    LS_RETURN_IF_ERROR(CheckInitialPoseInMap(init, session->map().get(), what));
  }
  const double open_s = Since(t0);
  ProgressFn rest;
  if (progress) rest = [&](double f, std::string_view stage) { progress(lo + (1 - lo) * (0.1 + 0.9 * f), stage); };
  LS_ASSIGN_OR_RETURN(ReportSummary summary,
                      WriteSessionReport(*session, project_path, plot_renderer, with_table, rest, cancel));
  summary.timings.open_s = open_s;
  summary.timings.total_s = Since(t0);
  return summary;
}

}  // namespace locstudio
