// The report's relocalization section: table, CSV, explainer figures, plot.

#include "engine/report/report_reloc.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/report/reloc_explain.h"
#include "maps/image_codec.h"

namespace locstudio {

namespace {

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// File names keep letters, digits, '-' and '_' of the run's name.
std::string FileStem(const std::string& name) {
  std::string out;
  for (char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out;
}

void AttemptTable(std::ostringstream& out, const std::vector<RelocAttempt>& attempts, Timestamp start) {
  out << "<table><tr><th>#</th><th>t [s]</th><th class=l>trigger</th><th>best keyframe</th><th>d_rs</th>"
         "<th>d_nrs</th><th>clusters</th><th>best Scan2Map</th><th>current Scan2Map</th><th>d_pose [m]</th>"
         "<th>T_pose [m]</th><th class=l>accepted</th><th class=l>reason</th></tr>\n";
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const RelocAttempt& a = attempts[i];
    const RelocMatch* best = a.observation.top.empty() ? nullptr : &a.observation.top.front();
    out << "<tr><td>" << i << "</td><td>" << Fixed(StampToSeconds(a.stamp - start), 2) << "</td><td class=l>"
        << HtmlEscape(a.trigger) << "</td><td>" << (best ? std::to_string(best->id) : "–") << "</td><td>"
        << (best ? Fixed(best->distance, 3) : "–") << "</td><td>" << (best ? Fixed(best->d_nrs, 2) : "–") << "</td><td>"
        << a.observation.clusters.size() << "</td><td>"
        << (a.candidates.empty() ? "–" : Fixed(a.candidates.front().scan.score, 1)) << "</td><td>"
        << (a.current_scan ? Fixed(a.current_scan->score, 1) : "–") << "</td><td>"
        << (a.judgement.judged ? Fixed(a.judgement.d_pose_m, 2) : "–") << "</td><td>" << Fixed(a.judgement.t_pose_m, 2)
        << "</td><td class=\"l " << (a.accepted ? "better" : "") << "\">" << (a.accepted ? "yes" : "no")
        << "</td><td class=l style=\"white-space:normal;min-width:320px\">" << HtmlEscape(a.reason) << "</td></tr>\n";
  }
  out << "</table>\n";
}

// T_pose (Eq. 5) and d_pose of every judged attempt, accepted green, refused grey.
plots::PlotSpec JudgementPlot(const std::string& run, const std::vector<RelocAttempt>& attempts) {
  plots::PlotSpec spec;
  spec.kind = plots::PlotKind::kScatter;
  spec.title = run + ": T_pose against d_pose per attempt (Eq. 5)";
  spec.x_label = "attempt", spec.y_label = "distance", spec.y_unit = "m";
  spec.y_from_zero = true;
  plots::Series t_pose{"T_pose", {}, {}, plots::Color{31, 119, 180}};
  plots::Series accepted{"d_pose, accepted", {}, {}, plots::Color{26, 127, 55}};
  plots::Series refused{"d_pose, refused", {}, {}, plots::Color{150, 150, 150}};
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const RelocAttempt& a = attempts[i];
    t_pose.x.push_back(static_cast<double>(i)), t_pose.y.push_back(a.judgement.t_pose_m);
    if (!a.judgement.judged) continue;
    plots::Series& s = a.accepted ? accepted : refused;
    s.x.push_back(static_cast<double>(i)), s.y.push_back(a.judgement.d_pose_m);
  }
  for (plots::Series* s : {&t_pose, &accepted, &refused}) {
    if (!s->x.empty()) spec.series.push_back(std::move(*s));
  }
  return spec;
}

// One run's table, CSV, figures and plot.
Status RunSection(const Session& session, const PipelineRun& run, const plots::PlotRenderer& plot_renderer, bool embed,
                  const ReportWriteFn& write, std::ostringstream& out) {
  const std::vector<RelocAttempt>& attempts = run.run.relocalizations;
  const Timestamp start = session.info().log_start;
  const std::string stem = FileStem(run.spec.name);
  std::size_t accepted = 0;
  for (const RelocAttempt& a : attempts) accepted += a.accepted;
  out << "<h3>" << HtmlEscape(run.spec.name) << "</h3>\n<p class=note>" << attempts.size() << " attempts, " << accepted
      << " accepted. Also in <a href=\"relocalizations_" << stem << ".csv\">relocalizations_" << stem
      << ".csv</a>.</p>\n";
  // A long table folds away (the CSV has it too); the figures follow it.
  const bool fold = attempts.size() > kRelocTableOpenRows;
  if (fold) out << "<details><summary>the table of all " << attempts.size() << " attempts</summary>\n";
  AttemptTable(out, attempts, start);
  if (fold) out << "</details>\n";
  LS_RETURN_IF_ERROR(write("relocalizations_" + stem + ".csv", RelocAttemptsCsv(attempts, start)));
  const std::vector<std::size_t> picked = ExplainedAttempts(attempts, kRelocFigureCap);
  std::vector<Timestamp> stamps;
  for (std::size_t i : picked) stamps.push_back(attempts[i].stamp);
  std::vector<std::optional<Image>> queries(picked.size());
  if (session.log_source()) {
    auto images = CameraImagesAt(*session.log_source(), stamps);
    if (images.ok()) queries = std::move(*images);
  }
  for (std::size_t k = 0; k < picked.size(); ++k) {
    const RelocAttempt& a = attempts[picked[k]];
    LS_ASSIGN_OR_RETURN(const Image fig, RenderRelocFigure(session, a, session.hybrid_map().get(), queries[k]));
    LS_ASSIGN_OR_RETURN(std::string png, EncodePng(fig));
    const std::string file = "reloc_" + stem + "_" + std::to_string(picked[k]) + ".png";
    LS_RETURN_IF_ERROR(write(file, png));
    const HtmlImage img{file,
                        "Attempt " + std::to_string(picked[k]) + " at " + Fixed(StampToSeconds(a.stamp - start), 2) +
                            " s: " + RelocVerdict(a),
                        "reloc",
                        embed ? std::move(png) : "",
                        fig.width,
                        fig.height};
    out << FigureHtml(img, embed);
  }
  const plots::PlotSpec plot = JudgementPlot(run.spec.name, attempts);
  if (!plot.series.empty()) {
    LS_ASSIGN_OR_RETURN(std::string png, plot_renderer.RenderPng(plot, 720, 300));
    const std::string file = "plots/reloc_judgement_" + stem + ".png";
    LS_RETURN_IF_ERROR(write(file, png));
    out << FigureHtml({file, plot.title, "reloc", embed ? std::move(png) : "", 720, 300}, embed);
  }
  return Status::Ok();
}

}  // namespace

Expected<std::string> BuildRelocSection(const Session& session, const std::vector<const PipelineRun*>& runs,
                                        const plots::PlotRenderer& plot_renderer, bool embed_images,
                                        const ReportWriteFn& write) {
  std::ostringstream out;
  bool any = false;
  for (const PipelineRun* run : runs) {
    if (run == nullptr || run->run.relocalizations.empty()) continue;
    if (!any) {
      out << "<p class=note>Each relocalization attempt from the keyframe library (Chen et al., \"A Study of "
             "Sensor-Fusion Mechanism for Mobile Robot Global Localization\", Secs. 5-6): the query's best "
             "keyframe by GIST distance d_rs (Eq. 1) and its normalized similarity d_nrs, the k-means clusters of "
             "the top keyframes, the best candidate's sparse Scan2Map score (Eq. 4) against the current pose's, "
             "and Eq. 5's judgement: the update is accepted when d_pose, the candidate's distance to the current "
             "pose, is within T_pose. The figures show the query image, the top keyframes, and the map around "
             "the cluster centres (numbered by Scan2Map rank).</p>\n";
      any = true;
    }
    LS_RETURN_IF_ERROR(RunSection(session, *run, plot_renderer, embed_images, write, out));
  }
  return out.str();
}

}  // namespace locstudio
