// index.html: one static page, inline CSS, no script, no network.

#include "engine/report/report_html.h"

#include "engine/report/kidnap_table.h"
#include "engine/report/metrics.h"
#include "engine/report/report_plots.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace locstudio {

namespace {

const char* kCss =
    R"(body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:0;color:#202020;background:#f6f7f9}
main{max-width:1440px;margin:0 auto;padding:16px 24px 48px}
header{background:#27313d;color:#fff;padding:18px 24px}header h1{margin:0 0 4px;font-size:22px}
header p{margin:2px 0;color:#c9d1da;font-size:13px}
h2{border-bottom:2px solid #d0d5dc;padding-bottom:4px;margin-top:32px;font-size:18px}
h3{font-size:15px;margin:18px 0 6px}
nav a{margin-right:14px;color:#1f5fa8;text-decoration:none;font-size:13px}
table{border-collapse:collapse;margin:8px 0 16px;font-size:13px;background:#fff}
th,td{border:1px solid #d0d5dc;padding:4px 8px;text-align:right;white-space:nowrap}
th{background:#eef1f4}td.l,th.l{text-align:left}
.better{color:#1a7f37;font-weight:bold}.worse{color:#c62828;font-weight:bold}.fail{color:#c62828}
figure{display:inline-block;margin:6px 10px 12px 0;background:#fff;border:1px solid #d0d5dc;padding:6px;vertical-align:top}
figure img{display:block;max-width:100%;height:auto}figcaption{font-size:12px;color:#555;margin-top:4px}
pre{background:#fff;border:1px solid #d0d5dc;padding:8px;font-size:12px;overflow-x:auto;max-height:420px}
details{margin:4px 0 10px}summary{cursor:pointer;font-size:13px}
.swatch{display:inline-block;width:12px;height:12px;border-radius:2px;margin-right:6px;vertical-align:-1px}
.note{font-size:12px;color:#555})";

std::string Num(double v, int precision = 4) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const Metric* Find(const PipelineMetrics& m, const std::string& key) {
  for (const auto& x : m.metrics) {
    if (x.key == key) return &x;
  }
  return nullptr;
}

void Figure(std::ostringstream& out, const HtmlImage& img, bool embed) {
  out << "<figure><a href=\"" << HtmlEscape(img.file) << "\"><img alt=\"" << HtmlEscape(img.caption) << "\"";
  if (img.width_px > 0) out << " width=\"" << img.width_px << "\" height=\"" << img.height_px << "\"";
  if (embed && !img.png.empty()) {
    out << " src=\"data:image/png;base64," << Base64(img.png) << "\"";
  } else {
    out << " src=\"" << HtmlEscape(img.file) << "\"";
  }
  out << "></a><figcaption>" << HtmlEscape(img.caption) << "</figcaption></figure>\n";
}

}  // namespace

std::string FigureHtml(const HtmlImage& img, bool embed) {
  std::ostringstream out;
  Figure(out, img, embed);
  return out.str();
}

namespace {

void Figures(std::ostringstream& out, const HtmlReport& r, const std::string& section) {
  for (const auto& img : r.images) {
    if (img.section == section) Figure(out, img, r.embed_images);
  }
}

void SummaryTable(std::ostringstream& out, const HtmlReport& r) {
  out << "<table><tr><th class=l>pipeline</th><th class=l>kind</th><th>ATE RMSE [m]</th><th>ATE max [m]</th>"
         "<th>RPE RMSE [m]</th><th>GT RMSE x [m]</th><th>GT RMSE y [m]</th><th>GT RMSE θ [deg]</th>"
         "<th>update median [ms]</th><th>real time ×</th><th class=l>run</th></tr>\n";
  const auto& specs = r.session->project().pipelines;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    out << "<tr><td class=l><span class=swatch style=\"background:" << RunColor(i).HexText() << "\"></span>"
        << HtmlEscape(specs[i].name) << "</td><td class=l>" << HtmlEscape(specs[i].pipeline) << "</td>";
    if (r.runs[i] == nullptr) {
      out << "<td colspan=8 class=\"l fail\">failed: " << HtmlEscape(r.run_errors[i]) << "</td><td></td></tr>\n";
      continue;
    }
    const PipelineMetrics& m = r.metrics[i];
    for (const char* key : {"ate_rmse_m", "ate_max_m", "rpe_rmse_m", "gt_rmse_x_m", "gt_rmse_y_m", "gt_rmse_yaw_deg",
                            "update_median_ms", "real_time_factor"}) {
      const Metric* x = Find(m, key);
      out << "<td>" << (x ? Num(x->value) : "–") << "</td>";
    }
    out << "<td class=l>" << (r.reused[i] ? "reused" : "ran");
    if (!r.runs[i]->evaluation_error.empty())
      out << " (no evaluation: " << HtmlEscape(r.runs[i]->evaluation_error) << ")";
    out << "</td></tr>\n";
  }
  out << "</table>\n";
}

void ErrorTables(std::ostringstream& out, const HtmlReport& r) {
  out << "<p class=note>MAX / MEAN / RMS / SSE of the translation errors, as the RGB-TOF paper's Tables II-IV "
         "tabulate them (ATE: per pose, no alignment; RPE: over "
      << Num(r.session->project().evaluation.rpe_delta) << " "
      << HtmlEscape(r.session->project().evaluation.rpe_delta_unit)
      << ").</p>\n<table><tr><th class=l>pipeline</th><th class=l>error</th><th>count</th><th>MAX [m]</th>"
         "<th>MEAN [m]</th><th>RMS [m]</th><th>SSE [m²]</th></tr>\n";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (r.runs[i] == nullptr || !r.runs[i]->evaluation) continue;
    const EvaluationResult& e = *r.runs[i]->evaluation;
    for (const auto& [label, t] :
         {std::pair<const char*, const ErrorTable*>{"ATE", &e.ate_table}, {"RPE", &e.rpe_table}}) {
      out << "<tr><td class=l>" << HtmlEscape(r.runs[i]->spec.name) << "</td><td class=l>" << label << "</td><td>"
          << t->count << "</td><td>" << Fixed(t->max, 4) << "</td><td>" << Fixed(t->mean, 4) << "</td><td>"
          << Fixed(t->rms, 4) << "</td><td>" << Num(t->sse, 5) << "</td></tr>\n";
    }
  }
  out << "</table>\n";
}

void GtPointTable(std::ostringstream& out, const HtmlReport& r) {
  const auto& points = r.session->gt_points();
  out << "<p class=note>Error of each run's estimate at each ground-truth point (estimate − truth), and the RMSE "
         "over the points in x, y and θ (VACF paper, Eq. (7), Tables 4-7).</p>\n<table><tr><th class=l>point</th>"
         "<th>t [s]</th>";
  std::vector<const GtPointsResult*> results;
  for (const auto* run : r.runs) {
    if (run == nullptr || !run->evaluation || !run->evaluation->gt_points) continue;
    results.push_back(&*run->evaluation->gt_points);
    out << "<th colspan=3>" << HtmlEscape(run->spec.name) << " Δx, Δy [m], Δθ [deg]</th>";
  }
  out << "</tr>\n";
  const Timestamp start = r.session->info().log_start;
  for (std::size_t k = 0; k < points.size(); ++k) {
    out << "<tr><td class=l>" << HtmlEscape(points[k].name) << "</td><td>"
        << Fixed(StampToSeconds(points[k].stamp - start), 1) << "</td>";
    for (const auto* g : results) {
      if (k >= g->points.size() || !g->points[k].matched) {
        out << "<td colspan=3>no estimate</td>";
        continue;
      }
      const GtPointError& e = g->points[k];
      out << "<td>" << Fixed(e.dx_m, 3) << "</td><td>" << Fixed(e.dy_m, 3) << "</td><td>" << Fixed(e.dyaw_deg, 2)
          << "</td>";
    }
    out << "</tr>\n";
  }
  out << "<tr><th class=l>RMSE</th><th></th>";
  for (const auto* g : results) {
    out << "<th>" << Fixed(g->rmse_x_m, 3) << "</th><th>" << Fixed(g->rmse_y_m, 3) << "</th><th>"
        << Fixed(g->rmse_yaw_deg, 2) << "</th>";
  }
  out << "</tr></table>\n";
}

// The table over seeds in the shape of the VACF paper's Tables 4-7: mean ±
// std of the RMSE at the GT points, the best mean of a column in bold, the
// second underlined (as the paper marks them), and each seed's failures.
void SeedTableSection(std::ostringstream& out, const SeedTable& t) {
  std::string seeds;
  for (int s : t.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  out << "<p class=note>Every pipeline on the scenario simulated with each of the seeds " << seeds
      << " (people, noise and filters drawn anew; pipeline seed + scenario seed): RMSE at the ground-truth points "
         "(Eq. (7)), mean ± sample std over the seeds, min–max below; bold the best mean of a column, underlined "
         "the second (the paper's Tables 4-7).</p>\n<table><tr><th class=l>method</th><th>X [m]</th><th>Y [m]</th>"
         "<th>θ [deg]</th><th>XY [m]</th><th>ATE [m]</th><th>runs</th></tr>\n";
  using Pick = const Spread SeedRow::*;
  const std::vector<std::pair<Pick, int>> columns = {
      {&SeedRow::x, 3}, {&SeedRow::y, 3}, {&SeedRow::yaw, 2}, {&SeedRow::xy, 3}, {&SeedRow::ate, 3}};
  const auto rank = [&](Pick pick, std::size_t row) {
    int better = 0;
    const Spread& mine = t.rows[row].*pick;
    for (const SeedRow& other : t.rows) better += (other.*pick).n > 0 && (other.*pick).mean < mine.mean;
    return better;
  };
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const SeedRow& row = t.rows[i];
    out << "<tr><td class=l>" << HtmlEscape(row.pipeline) << "</td>";
    for (const auto& [pick, decimals] : columns) {
      const Spread& s = row.*pick;
      if (s.n == 0) {
        out << "<td>–</td>";
        continue;
      }
      const int place = rank(pick, i);
      const char* open = place == 0 ? "<b>" : place == 1 ? "<u>" : "";
      const char* close = place == 0 ? "</b>" : place == 1 ? "</u>" : "";
      out << "<td>" << open << Fixed(s.mean, decimals) << " ± " << Fixed(s.std, decimals) << close << "<br><small>"
          << Fixed(s.min, decimals) << "–" << Fixed(s.max, decimals) << "</small></td>";
    }
    out << "<td>" << row.x.n << "/" << row.samples.size() << "</td></tr>\n";
  }
  out << "</table>\n";
  for (const SeedRow& row : t.rows) {
    for (const SeedSample& s : row.samples) {
      if (!s.ok) {
        out << "<p class=note>" << HtmlEscape(row.pipeline) << ", seed " << s.seed << ": " << HtmlEscape(s.error)
            << "</p>\n";
      }
    }
  }
}

void TimingTable(std::ostringstream& out, const HtmlReport& r) {
  out << "<table><tr><th class=l>pipeline</th><th>scans</th><th>updates</th><th>update median [ms]</th>"
         "<th>update p95 [ms]</th><th>CPU [s]</th><th>wall [s]</th><th>log [s]</th><th>real time ×</th></tr>\n";
  for (const auto* run : r.runs) {
    if (run == nullptr) continue;
    const RunTimings& t = run->run.timings;
    out << "<tr><td class=l>" << HtmlEscape(run->spec.name) << "</td><td>" << run->run.diagnostics.size() << "</td><td>"
        << t.updates << "</td><td>" << Fixed(t.update_median_ms, 3) << "</td><td>" << Fixed(t.update_p95_ms, 3)
        << "</td><td>" << Fixed(t.cpu_s, 3) << "</td><td>" << Fixed(t.total_s, 3) << "</td><td>"
        << Fixed(t.log_duration_s, 1) << "</td><td>" << Fixed(t.real_time_factor, 0) << "</td></tr>\n";
  }
  out << "</table>\n<p class=note>Timings are of this machine and run; the CPU time is the process's during the "
         "replay.</p>\n";
}

// The tracking health of the visual runs (none: no table).
void VisualHealthTable(std::ostringstream& out, const HtmlReport& r) {
  bool header = false;
  for (const auto* run : r.runs) {
    if (run == nullptr) continue;
    const auto v = VisualHealthOf(run->run.diagnostics);
    if (!v) continue;
    if (!header) {
      out << "<table><tr><th class=l>pipeline</th><th>frames</th><th>tracking failed</th><th>failure stretches</th>"
             "<th>longest [s]</th><th>features</th><th>matches</th><th>inliers</th><th>RANSAC iterations</th>"
             "<th>NIS mean</th></tr>\n";
      header = true;
    }
    out << "<tr><td class=l>" << HtmlEscape(run->spec.name) << "</td><td>" << v->steps << "</td><td>" << v->failed
        << " (" << Fixed(v->failed_pct, 1) << " %)</td><td>" << v->failure_stretches << "</td><td>"
        << Fixed(v->longest_failure_s, 2) << "</td><td>" << Num(v->features_median) << "</td><td>"
        << Num(v->matches_median) << "</td><td>" << Num(v->inliers_median) << "</td><td>"
        << Num(v->ransac_iterations_median) << "</td><td>" << (v->nis_updates > 0 ? Fixed(v->nis_mean, 2) : "")
        << "</td></tr>\n";
  }
  if (header) {
    out << "</table>\n<p class=note>Visual runs, per camera frame: medians of the keypoints with depth, their "
           "matches against the local map, the RANSAC PnP inliers and iterations (Eq. 9 of the RGB-TOF paper); a "
           "failed frame's motion is unknown (not zero). NIS: the EKF's normalized innovation squared of its VO "
           "updates.</p>\n";
  }
}

void ComparisonTable(std::ostringstream& out, const HtmlReport& r) {
  const Comparison& c = *r.comparison;
  out << "<p class=note>Against the report in <code>" << HtmlEscape(c.old_dir)
      << "</code>. Lower is better except for the real-time factor and the pose count; timings are noisy and "
         "never count as a regression.</p>\n";
  const auto regressions = Regressions(c, r.regression_pct);
  if (!regressions.empty()) {
    out << "<p class=worse>" << regressions.size() << " accuracy metric(s) worse by more than " << Num(r.regression_pct)
        << " %:</p><ul>";
    for (const auto& s : regressions) out << "<li>" << HtmlEscape(s) << "</li>";
    out << "</ul>\n";
  }
  out << "<table><tr><th class=l>pipeline</th><th class=l>metric</th><th>old</th><th>new</th><th>Δ</th><th>Δ %</th>"
         "<th class=l>verdict</th></tr>\n";
  for (const auto& d : c.diffs) {
    const char* verdict = d.better ? "better" : (d.worse ? "worse" : "same");
    out << "<tr><td class=l>" << HtmlEscape(d.pipeline) << "</td><td class=l>" << HtmlEscape(d.key) << "</td><td>"
        << Num(d.old_value, 6) << "</td><td>" << Num(d.new_value, 6) << "</td><td>" << Num(d.delta, 3) << "</td><td>"
        << Fixed(d.delta_pct, 1) << "</td><td class=\"l " << (d.accuracy ? verdict : "") << "\">" << verdict
        << (d.accuracy ? "" : " (timing)") << "</td></tr>\n";
  }
  out << "</table>\n";
  for (const auto& p : c.only_old) out << "<p class=note>only in the old report: " << HtmlEscape(p) << "</p>\n";
  for (const auto& p : c.only_new) out << "<p class=note>new in this report: " << HtmlEscape(p) << "</p>\n";
}

void Parameters(std::ostringstream& out, const HtmlReport& r) {
  const auto& specs = r.session->project().pipelines;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const PipelineSpec& s = specs[i];
    out << "<h3>" << HtmlEscape(s.name) << " (" << HtmlEscape(s.pipeline) << ")</h3>\n<p class=note>seed " << s.seed
        << ", initial pose " << HtmlEscape(s.init);
    if (r.runs[i] != nullptr) out << " = " << HtmlEscape(InitialPoseText(r.runs[i]->initial));
    out << "; set in the project:";
    if (s.params.empty()) out << " nothing (all defaults)";
    for (const auto& p : s.params) out << " <code>" << HtmlEscape(p.section + "." + p.key + "=" + p.value) << "</code>";
    out << "</p>\n";
    if (r.runs[i] != nullptr) {
      out << "<details><summary>every parameter as run</summary><pre>" << HtmlEscape(r.runs[i]->params_yaml)
          << "</pre></details>\n";
    }
  }
}

void ManifestTable(std::ostringstream& out, const HtmlReport& r) {
  const Manifest& m = *r.manifest;
  out << "<p class=note>locstudio " << HtmlEscape(m.program_version)
      << (m.git_id.empty() ? "" : ", build " + HtmlEscape(m.git_id)) << ". Also in <a href=\"manifest.json\">"
      << "manifest.json</a>.</p>\n<table><tr><th class=l>input</th><th class=l>path</th><th "
         "class=l>SHA-256</th></tr>\n";
  for (const auto& in : m.inputs) {
    out << "<tr><td class=l>" << HtmlEscape(in.role) << "</td><td class=l>" << HtmlEscape(in.path)
        << "</td><td class=l><code>" << in.sha256 << "</code></td></tr>\n";
  }
  if (!m.map_cells_sha256.empty()) {
    out << "<tr><td class=l>map cells</td><td class=l>" << HtmlEscape(r.session->info().map_source)
        << "</td><td class=l><code>" << m.map_cells_sha256 << "</code></td></tr>\n";
  }
  const auto& specs = r.session->project().pipelines;
  for (std::size_t i = 0; i < specs.size() && i < m.run_keys.size(); ++i) {
    out << "<tr><td class=l>run key</td><td class=l>" << HtmlEscape(specs[i].name) << "</td><td class=l><code>"
        << m.run_keys[i] << "</code></td></tr>\n";
  }
  out << "</table>\n<p class=note>Files: <a href=\"metrics.json\">metrics.json</a>, <a href=\"metrics.csv\">"
         "metrics.csv</a>, <a href=\"metrics.md\">metrics.md</a>, <a href=\"metrics.tex\">metrics.tex</a>, "
         "runs/&lt;pipeline&gt;/ (trajectory.tum, diagnostics.csv, params.yaml, run.json)"
      << (r.comparison ? ", <a href=\"compare.json\">compare.json</a>" : "") << ".</p>\n";
}

}  // namespace

std::string BuildIndexHtml(const HtmlReport& r) {
  std::ostringstream out;
  const Session& s = *r.session;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << HtmlEscape(r.title)
      << "</title>\n<style>" << kCss << "</style></head><body>\n<header><h1>" << HtmlEscape(r.title)
      << "</h1>\n<p>project <b>" << HtmlEscape(s.project().name) << "</b> · log: " << HtmlEscape(s.info().log_source)
      << " (" << Fixed(s.info().log_duration_s(), 1) << " s, " << s.info().count(SensorKind::kLaserScan) << " scans, "
      << s.ground_truth().size() << " ground-truth poses) · map: " << HtmlEscape(s.info().map_source);
  if (s.map())
    out << " (" << s.map()->width() << "×" << s.map()->height() << " cells at " << Num(s.map()->resolution()) << " m)";
  if (!s.info().keyframe_source.empty()) out << " · keyframes: " << HtmlEscape(s.info().keyframe_source);
  out << "</p>\n<p>" << s.gt_points().size() << " ground-truth points · generated " << HtmlEscape(r.generated)
      << "</p></header>\n<main>\n<nav><a href=\"#summary\">Summary</a><a href=\"#map\">Map</a><a "
         "href=\"#layers\">Where</a><a href=\"#errors\">"
         "Errors</a><a href=\"#tables\">MAX/MEAN/RMS/SSE</a><a href=\"#gt_points\">Ground-truth points</a><a "
         "href=\"#timing\">Timing</a><a href=\"#health\">Health</a>"
      << (r.reloc_html.empty() ? "" : "<a href=\"#reloc\">Relocalization</a>")
      << (r.comparison ? "<a href=\"#compare\">Comparison</a>" : "")
      << "<a href=\"#parameters\">Parameters</a><a href=\"#manifest\">Manifest</a></nav>\n";
  out << "<section id=summary><h2>Summary</h2>\n";
  SummaryTable(out, r);
  out << "</section>\n<section id=map><h2>Map</h2>\n";
  Figures(out, r, "map");
  out << "</section>\n<section id=layers><h2>Where the runs erred, what changed</h2>\n";
  Figures(out, r, "layers");
  out << "</section>\n<section id=errors><h2>Errors over time</h2>\n";
  Figures(out, r, "errors");
  out << "</section>\n<section id=tables><h2>MAX / MEAN / RMS / SSE</h2>\n";
  ErrorTables(out, r);
  out << "</section>\n<section id=gt_points><h2>Ground-truth points</h2>\n";
  if (s.gt_points().empty()) {
    out << "<p class=note>The project has no ground-truth points.</p>\n";
  } else {
    Figures(out, r, "gt_points");
    GtPointTable(out, r);
  }
  if (r.seeds != nullptr) {
    out << "</section>\n<section id=seeds><h2>Over " << r.seeds->seeds.size() << " seeds</h2>\n";
    SeedTableSection(out, *r.seeds);
    KidnapTableSection(out, *r.seeds);
    Figures(out, r, "seeds");
  }
  out << "</section>\n<section id=timing><h2>Timing</h2>\n";
  TimingTable(out, r);
  out << "</section>\n<section id=health><h2>Health</h2>\n";
  VisualHealthTable(out, r);
  Figures(out, r, "health");
  out << "</section>\n";
  if (!r.reloc_html.empty()) out << "<section id=reloc><h2>Relocalization</h2>\n" << r.reloc_html << "</section>\n";
  if (r.comparison != nullptr) {
    out << "<section id=compare><h2>Comparison</h2>\n";
    ComparisonTable(out, r);
    out << "</section>\n";
  }
  out << "<section id=parameters><h2>Parameters</h2>\n";
  Parameters(out, r);
  out << "</section>\n<section id=manifest><h2>Manifest</h2>\n";
  ManifestTable(out, r);
  out << "</section>\n</main></body></html>\n";
  return out.str();
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static constexpr char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kTable[(v >> 18) & 63], out += kTable[(v >> 12) & 63], out += kTable[(v >> 6) & 63], out += kTable[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kTable[(v >> 18) & 63], out += kTable[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace locstudio
