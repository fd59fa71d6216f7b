#include "engine/study/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <filesystem>
#include <sstream>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/core/sha256.h"
#include "engine/io/csv_row.h"
#include "engine/project/project.h"
#include "engine/report/report_html.h"
#include "engine/study/study_analysis.h"
#include "engine/study/study_merge.h"
#include "engine/study/study_runner.h"

namespace locstudio {

namespace fs = std::filesystem;

namespace {

constexpr int kPlotW = 720, kPlotH = 420;

std::string Num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "–";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

struct MetricInfo {
  const char* name;
  const char* label;
  const char* unit;
};

MetricInfo InfoOf(const std::string& metric) {
  static const MetricInfo infos[] = {
      {"ate", "ATE RMSE", "m"},
      {"rmse_xy", "RMSE at the GT points (xy)", "m"},
      {"rmse_yaw", "RMSE at the GT points (θ)", "deg"},
      {"cpu_per_update", "CPU per update", "ms"},
      {"real_time_factor", "real-time factor", "x"},
      {"lost_s", "time lost", "s"},
      {"kidnap_recovered", "kidnaps recovered within 2 s", "share"},
      {"kidnap_time", "kidnap recovery time (median)", "s"},
      {"reloc_false", "false relocalizations (of those accepted)", "share"},
  };
  for (const MetricInfo& i : infos) {
    if (metric == i.name) return i;
  }
  return {"", "", ""};
}

std::string GoalText(const StudyObjective& o) { return std::string(o.minimize ? "min " : "max ") + o.metric; }

struct Page {
  std::ostringstream html;
  std::vector<HtmlImage> images;
};

// A plot as PNG into plots/ and a <figure> on the page.
Status AddPlot(const plots::PlotRenderer& renderer, const plots::PlotSpec& spec, const std::string& file,
               const std::string& caption, const std::string& staging, Page& page) {
  LS_ASSIGN_OR_RETURN(std::string png, renderer.RenderPng(spec, kPlotW, kPlotH));
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(staging) / file).string(), png));
  HtmlImage img{file, caption, "study", png, kPlotW, kPlotH};
  page.html << FigureHtml(img, true);
  return Status::Ok();
}

std::string ParamsText(const PointSummary& p) {
  std::string s;
  for (const auto& [name, value] : p.params) s += (s.empty() ? "" : ", ") + name + " = " + value;
  return s;
}

// The front of objectives[0] against objectives[k]: every point, the front's drawn over them.
plots::PlotSpec ParetoPlot(const std::vector<PointSummary>& points, const std::vector<std::size_t>& front,
                           const StudyObjective& a, const StudyObjective& b) {
  plots::PlotSpec spec;
  spec.kind = plots::PlotKind::kScatter;
  spec.title = "Pareto front: " + GoalText(a) + " against " + GoalText(b);
  spec.x_label = InfoOf(b.metric).label, spec.x_unit = InfoOf(b.metric).unit;
  spec.y_label = InfoOf(a.metric).label, spec.y_unit = InfoOf(a.metric).unit;
  const double cap_x = FrontAxisEnd(points, front, b.metric), cap_y = FrontAxisEnd(points, front, a.metric);
  plots::Series all{"points (mean over runs)", {}, {}, plots::Color::Hex(0x9a9a9a)};
  plots::Series beyond{"", {}, {}, plots::Color::Hex(0xff9f40)};
  plots::Series best{"Pareto front (all objectives)", {}, {}, plots::Color::Hex(0xd62728)};
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = points[i].Mean(b.metric), y = points[i].Mean(a.metric);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const bool on_front = std::find(front.begin(), front.end(), i) != front.end();
    const bool out = x > cap_x || y > cap_y;
    plots::Series& to = on_front ? best : out ? beyond : all;
    if (out) worst = std::max(worst, y > cap_y ? y : x);
    to.x.push_back(std::min(x, cap_x));
    to.y.push_back(std::min(y, cap_y));
  }
  spec.series = {all, best};
  if (!beyond.x.empty()) {
    char name[160];
    std::snprintf(name, sizeof name, "%zu beyond the axis (up to %.3g), at its edge", beyond.x.size(), worst);
    beyond.name = name;
    spec.series.insert(spec.series.begin() + 1, beyond);
  }
  return spec;
}

plots::PlotSpec SensitivityPlot(const SensitivityCurve& c) {
  plots::PlotSpec spec;
  const MetricInfo info = InfoOf(c.metric);
  spec.title = std::string(info.label) + " against " + c.parameter + (c.binned ? " (quantile bins)" : "");
  spec.y_label = info.label, spec.y_unit = info.unit;
  spec.x_label = c.parameter;
  const bool numeric = std::all_of(c.x.begin(), c.x.end(), [](double x) { return std::isfinite(x); });
  if (!numeric) {
    spec.kind = plots::PlotKind::kBars;
    spec.categories = c.labels;
    plots::Series s{"mean over the runs", {}, {}, {}};
    for (const Spread& y : c.y) s.y.push_back(y.n > 0 ? y.mean : 0.0);
    spec.series = {s};
    return spec;
  }
  spec.kind = plots::PlotKind::kLine;
  plots::Series median{"median of the runs", {}, {}, {}};
  plots::Band band{"middle half of the runs (seeds, projects, other parameters)", {}, {}, {}, {}};
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (c.y[i].n == 0) continue;
    median.x.push_back(c.x[i]);
    median.y.push_back(c.quartiles[i][1]);
    band.x.push_back(c.x[i]);
    band.y_low.push_back(c.quartiles[i][0]);
    band.y_high.push_back(c.quartiles[i][2]);
  }
  spec.series = {median};
  spec.bands = {band};
  return spec;
}

// A heat map as a table, each cell shaded from green (best) to red (worst).
std::string HeatMapHtml(const HeatMap& h, bool minimize) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& row : h.cells) {
    for (const Spread& s : row) {
      if (s.n > 0) lo = std::min(lo, s.mean), hi = std::max(hi, s.mean);
    }
  }
  std::ostringstream o;
  o << "<table class=\"heat\"><caption>" << HtmlEscape(InfoOf(h.metric).label) << " (mean) over "
    << HtmlEscape(h.x_parameter) << " (columns) and " << HtmlEscape(h.y_parameter) << " (rows)</caption><tr><th>"
    << HtmlEscape(h.y_parameter) << " \\ " << HtmlEscape(h.x_parameter) << "</th>";
  for (const std::string& x : h.xs) o << "<th>" << HtmlEscape(x) << "</th>";
  o << "</tr>";
  for (std::size_t iy = 0; iy < h.ys.size(); ++iy) {
    o << "<tr><th>" << HtmlEscape(h.ys[iy]) << "</th>";
    for (std::size_t ix = 0; ix < h.xs.size(); ++ix) {
      const Spread& s = h.cells[iy][ix];
      if (s.n == 0) {
        o << "<td>–</td>";
        continue;
      }
      double u = hi > lo ? (s.mean - lo) / (hi - lo) : 0.0;
      if (!minimize) u = 1.0 - u;  // u: 0 best, 1 worst
      const int r = static_cast<int>(80 + 175 * u), g = static_cast<int>(200 - 120 * u), b = 90;
      o << "<td style=\"background:rgb(" << r << "," << g << "," << b << ")\">" << Num(s.mean) << "</td>";
    }
    o << "</tr>";
  }
  o << "</table>";
  return o.str();
}

std::string PointsCsv(const Study& study, const std::vector<PointSummary>& points,
                      const std::vector<std::size_t>& only) {
  std::string out = "point,pipeline";
  for (const StudyParameter& p : study.parameters) out += "," + QuoteCsvField(p.Name());
  for (const std::string& m : StudyMetricNames()) out += "," + m + "_mean," + m + "_std";
  out += ",runs,failed\n";
  const auto row = [&](const PointSummary& p) {
    out += std::to_string(p.point) + "," + QuoteCsvField(p.pipeline);
    for (const StudyParameter& sp : study.parameters) {
      std::string v;
      for (const auto& [name, value] : p.params) {
        if (name == sp.Name()) v = value;
      }
      out += "," + QuoteCsvField(v);
    }
    for (const std::string& m : StudyMetricNames()) {
      const auto it = p.metrics.find(m);
      out += it == p.metrics.end() ? ",," : "," + Num(it->second.mean, 10) + "," + Num(it->second.std, 10);
    }
    out += "," + std::to_string(p.runs) + "," + std::to_string(p.failed) + "\n";
  };
  if (only.empty()) {
    for (const PointSummary& p : points) row(p);
  } else {
    for (std::size_t i : only) row(points[i]);
  }
  return out;
}

void FrontTable(const Study& study, const std::vector<PointSummary>& points, const std::vector<std::size_t>& front,
                Page& page) {
  page.html << "<table><tr><th>point</th><th>pipeline</th><th>parameters</th>";
  for (const StudyObjective& o : study.objectives) page.html << "<th>" << HtmlEscape(GoalText(o)) << "</th>";
  page.html << "<th>runs</th></tr>";
  for (std::size_t i : front) {
    const PointSummary& p = points[i];
    page.html << "<tr><td>" << p.point << "</td><td>" << HtmlEscape(p.pipeline) << "</td><td>"
              << HtmlEscape(ParamsText(p)) << "</td>";
    for (const StudyObjective& o : study.objectives) {
      const auto it = p.metrics.find(o.metric);
      page.html << "<td>" << (it == p.metrics.end() ? "–" : Num(it->second.mean) + " ± " + Num(it->second.std, 2))
                << "</td>";
    }
    page.html << "<td>" << p.runs - p.failed << "/" << p.runs << "</td></tr>";
  }
  page.html << "</table>";
}

Status Sections(const Study& study, const std::vector<StudyRow>& rows, const std::vector<PointSummary>& points,
                const std::vector<std::size_t>& front, const plots::PlotRenderer& renderer, const std::string& staging,
                Page& page) {
  page.html << "<h2>Pareto front</h2>";
  if (study.objectives.size() >= 2) {
    for (std::size_t k = 1; k < study.objectives.size(); ++k) {
      const plots::PlotSpec spec = ParetoPlot(points, front, study.objectives[0], study.objectives[k]);
      page.html << "<h3>" << HtmlEscape(spec.title) << "</h3>";
      LS_RETURN_IF_ERROR(AddPlot(renderer, spec, "plots/pareto_" + std::to_string(k) + ".png",
                                 "Each point's mean over its runs; red: not beaten in every objective by another point",
                                 staging, page));
    }
  } else {
    page.html << "<p>The study names fewer than two objectives: no front to draw; the table ranks by "
              << (study.objectives.empty() ? "nothing" : HtmlEscape(GoalText(study.objectives[0]))) << ".</p>";
  }
  FrontTable(study, points, front, page);
  page.html << "<h2>Sensitivity to one parameter</h2><p>Each metric against one parameter (its values, or "
               "quantile bins of a sampled range), over the seeds, projects and the other parameters (the main "
               "effect): the line is the median of the runs, the band their middle half (25 % to 75 %), so a "
               "few lost tracks do not hide the typical run.</p>";
  int n = 0;
  for (std::size_t p = 0; p < study.parameters.size(); ++p) {
    for (const std::string& m : study.metrics) {
      const SensitivityCurve c = Sensitivity(study, rows, p, m);
      if (std::none_of(c.y.begin(), c.y.end(), [](const Spread& s) { return s.n > 0; })) continue;
      LS_RETURN_IF_ERROR(AddPlot(renderer, SensitivityPlot(c), "plots/sensitivity_" + std::to_string(n++) + ".png",
                                 c.parameter + " → " + m, staging, page));
    }
  }
  if (study.method == SamplingMethod::kGrid && study.parameters.size() >= 2) {
    page.html << "<h2>Heat maps</h2>";
    const StudyObjective first =
        study.objectives.empty() ? StudyObjective{study.metrics.front(), true} : study.objectives.front();
    for (const HeatMap& h : GridHeatMaps(study, rows, first.metric)) page.html << HeatMapHtml(h, first.minimize);
  }
  return Status::Ok();
}

}  // namespace

Expected<StudyReportSummary> WriteStudyReport(const std::string& study_dir, const std::string& out_dir,
                                              const LocalizerRegistry& registry, const plots::PlotRenderer& renderer) {
  LS_ASSIGN_OR_RETURN(std::string study_file, StudyFileOf(study_dir));
  LS_ASSIGN_OR_RETURN(Study study, LoadStudy(study_file, registry));
  LS_ASSIGN_OR_RETURN(std::string copy, ReadFileToString((fs::path(study_dir) / "study.yaml").string()));
  if (Sha256Hex(copy) != study.sha256) {
    return InvalidArgument(study_dir + " was run from another version of " + study_file + " (study.yaml differs)");
  }
  LS_ASSIGN_OR_RETURN(std::vector<StudyRow> rows, ReadStudyRows(study_dir));
  if (rows.empty()) return InvalidArgument(study_dir + ": no rows yet (run the study first)");
  SortStudyRows(study, rows);
  const std::vector<PointSummary> points = SummarizePoints(study, rows);
  const std::vector<std::size_t> front = ParetoFront(points, study.objectives);
  const std::vector<BestPoint> best = BestPoints(points, front, study.objectives);
  LS_ASSIGN_OR_RETURN(Project first, Project::Load(study.projects.front(), registry));
  const std::vector<ParameterSet> sets = BestParameterSets(study, first, points, best);

  LS_ASSIGN_OR_RETURN(const std::unique_ptr<PublishedOutput> output,
                      PublishedOutput::Begin(out_dir, PublishedOutput::Start::kEmpty));
  const std::string staging = output->staging();
  fs::create_directories(fs::path(staging) / "plots");
  Page page;
  page.html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << HtmlEscape(study.name)
            << "</title><style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:"
               "collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;font-size:13px}"
               "table.heat td{text-align:right}figure{display:inline-block;margin:0.5em}"
               "figure img{max-width:100%}</style></head><body>";
  page.html << "<h1>Study " << HtmlEscape(study.name) << "</h1><p>" << rows.size() << " runs, " << points.size()
            << " points (" << HtmlEscape(SamplingMethodName(study.method)) << "), seeds";
  for (int s : study.seeds) page.html << " " << s;
  page.html << "; projects:";
  for (const std::string& p : study.projects) page.html << " " << HtmlEscape(p);
  page.html << ". Generated " << StudyTimeNow() << ".</p>";
  LS_RETURN_IF_ERROR(Sections(study, rows, points, front, renderer, staging, page));
  page.html << "<h2>Best parameter sets</h2><p>In <a href=\"param_sets.yaml\">param_sets.yaml</a>, for "
            << HtmlEscape(study.projects.front())
            << " (copy it beside that project and the studio lists them):</p><ul>";
  for (std::size_t i = 0; i < best.size(); ++i) {
    page.html << "<li><b>" << HtmlEscape(sets[i].name) << "</b>: " << HtmlEscape(ParamsText(points[best[i].summary]))
              << "</li>";
  }
  page.html << "</ul><h2>Manifest</h2><pre>";
  auto manifest = ReadFileToString((fs::path(study_dir) / "manifest.json").string());
  page.html << HtmlEscape(manifest.ok() ? *manifest : manifest.status().message()) << "</pre></body></html>\n";

  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(staging) / "index.html").string(), page.html.str()));
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(staging) / "points.csv").string(), PointsCsv(study, points, {})));
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(staging) / "pareto.csv").string(), PointsCsv(study, points, front)));
  LS_RETURN_IF_ERROR(WriteParameterSets((fs::path(staging) / kParameterSetsFile).string(), sets));
  LS_RETURN_IF_ERROR(output->Publish());
  StudyReportSummary summary;
  summary.index_html = (fs::path(out_dir) / "index.html").string();
  summary.points = points.size();
  summary.rows = rows.size();
  summary.front = front.size();
  summary.sets = sets.size();
  return summary;
}

}  // namespace locstudio
