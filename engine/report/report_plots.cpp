// PlotSpecs of a report.

#include "engine/report/report_plots.h"

#include <cmath>
#include <functional>

#include "engine/plot/palette.h"

namespace locstudio {

namespace {

using plots::PlotKind;
using plots::PlotSpec;
using plots::Series;

PlotSpec Spec(PlotKind kind, std::string title, std::string x_label, std::string x_unit, std::string y_label,
              std::string y_unit) {
  PlotSpec s;
  s.kind = kind;
  s.title = std::move(title);
  s.x_label = std::move(x_label);
  s.x_unit = std::move(x_unit);
  s.y_label = std::move(y_label);
  s.y_unit = std::move(y_unit);
  return s;
}

bool AnyFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (std::isfinite(x)) return true;
  }
  return false;
}

// One health signal over time per run; runs without it are left out.
void AddHealth(std::vector<NamedPlot>& out, const std::vector<const PipelineRun*>& runs, Timestamp start,
               const std::string& stem, const std::string& title, const std::string& y_label, const std::string& y_unit,
               const std::function<double(const StepDiagnostics&)>& value) {
  PlotSpec spec = Spec(PlotKind::kLine, title, "time", "s", y_label, y_unit);
  spec.y_from_zero = true;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i] == nullptr) continue;
    Series s;
    s.name = runs[i]->spec.name;
    s.color = RunColor(i);
    // Signals exist on update steps only: join those (a NaN would break the line at every other scan).
    for (const auto& d : runs[i]->run.diagnostics) {
      const double v = value(d);
      if (!std::isfinite(v)) continue;
      s.x.push_back(StampToSeconds(d.stamp - start));
      s.y.push_back(v);
    }
    if (AnyFinite(s.y)) spec.series.push_back(std::move(s));
  }
  if (!spec.series.empty()) out.push_back({stem, "health", std::move(spec)});
}

// Errors: ATE per pose over time, its empirical CDF, and the RPE over time.
void AddErrorPlots(std::vector<NamedPlot>& out, const std::vector<const PipelineRun*>& runs, Timestamp start) {
  PlotSpec over_time = Spec(PlotKind::kLine, "Position error over time (no alignment)", "time", "s", "error", "m");
  over_time.y_from_zero = true;
  PlotSpec cdf = Spec(PlotKind::kStep, "Position error CDF", "error", "m", "fraction of poses", "");
  cdf.y_from_zero = true;
  cdf.y_max = 1.0;
  PlotSpec rpe = Spec(PlotKind::kLine, "Relative pose error over time", "time", "s", "RPE translation", "m");
  rpe.y_from_zero = true;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i] == nullptr || !runs[i]->evaluation) continue;
    const EvaluationResult& e = *runs[i]->evaluation;
    Series s;
    s.name = runs[i]->spec.name;
    s.color = RunColor(i);
    for (std::size_t k = 0; k < e.ate.stamps.size() && k < e.ate.errors_m.size(); ++k) {
      s.x.push_back(StampToSeconds(e.ate.stamps[k] - start));
      s.y.push_back(e.ate.errors_m[k]);
    }
    Series c = plots::CdfSeries(s.name, e.ate.errors_m);
    c.color = s.color;
    Series r;
    r.name = s.name;
    r.color = s.color;
    for (std::size_t k = 0; k < e.rpe.stamps.size() && k < e.rpe.translation_errors_m.size(); ++k) {
      r.x.push_back(StampToSeconds(e.rpe.stamps[k] - start));
      r.y.push_back(e.rpe.translation_errors_m[k]);
    }
    over_time.series.push_back(std::move(s));
    cdf.series.push_back(std::move(c));
    if (!r.x.empty()) rpe.series.push_back(std::move(r));
  }
  if (!over_time.series.empty()) {
    out.push_back({"ate_over_time", "errors", std::move(over_time)});
    out.push_back({"ate_cdf", "errors", std::move(cdf)});
  }
  if (!rpe.series.empty()) out.push_back({"rpe_over_time", "errors", std::move(rpe)});
}

// Ground-truth points: |error| in x, y and heading at each point, one bar per
// run; past kMaxBarPoints points, markers over the point's time instead (a
// bar chart's category axis costs time quadratic in its categories, and
// thousands of bars are no longer readable).
constexpr std::size_t kMaxBarPoints = 200;

void AddGtPointPlots(std::vector<NamedPlot>& out, const std::vector<GroundTruthPoint>& points,
                     const std::vector<const PipelineRun*>& runs, Timestamp start) {
  if (points.empty()) return;
  struct Axis {
    const char* stem;
    const char* title;
    const char* unit;
    double (*get)(const GtPointError&);
  };
  const Axis axes[] = {
      {"gt_points_x", "Error in x at each ground-truth point", "m", [](const GtPointError& e) { return e.dx_m; }},
      {"gt_points_y", "Error in y at each ground-truth point", "m", [](const GtPointError& e) { return e.dy_m; }},
      {"gt_points_yaw", "Heading error at each ground-truth point", "deg",
       [](const GtPointError& e) { return e.dyaw_deg; }},
  };
  const bool as_bars = points.size() <= kMaxBarPoints;
  for (const Axis& axis : axes) {
    PlotSpec plot = as_bars ? Spec(PlotKind::kBars, axis.title, "ground-truth point", "", "|error|", axis.unit)
                            : Spec(PlotKind::kScatter, axis.title, "time of the point", "s", "|error|", axis.unit);
    if (as_bars) {
      for (const auto& p : points) plot.categories.push_back(p.name);
    }
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (runs[i] == nullptr || !runs[i]->evaluation || !runs[i]->evaluation->gt_points) continue;
      const auto& errors = runs[i]->evaluation->gt_points->points;
      if (errors.size() != points.size()) continue;
      Series s;
      s.name = runs[i]->spec.name;
      s.color = RunColor(i);
      for (const auto& e : errors) {
        if (!as_bars && !e.matched) continue;
        if (!as_bars) s.x.push_back(StampToSeconds(e.stamp - start));
        s.y.push_back(e.matched ? std::abs(axis.get(e)) : 0.0);
      }
      plot.series.push_back(std::move(s));
    }
    if (!plot.series.empty()) out.push_back({axis.stem, "gt_points", std::move(plot)});
  }
}

}  // namespace

plots::Color RunColor(std::size_t i) { return plots::Color::Hex(RunRgb(i)); }

std::vector<NamedPlot> BuildReportPlots(const Session& session, const std::vector<const PipelineRun*>& runs) {
  std::vector<NamedPlot> out;
  const Timestamp start = session.info().log_start;
  AddErrorPlots(out, runs, start);
  AddGtPointPlots(out, session.gt_points(), runs, start);
  AddHealth(out, runs, start, "health_ess", "Effective sample size", "ESS", "particles",
            [](const StepDiagnostics& d) { return d.ess; });
  AddHealth(out, runs, start, "health_particles", "Particle count", "particles", "",
            [](const StepDiagnostics& d) { return d.particles >= 0 ? d.particles : StepDiagnostics::kNaN; });
  AddHealth(out, runs, start, "health_spread", "Position spread (largest std of the particle cloud)", "spread", "m",
            [](const StepDiagnostics& d) { return d.spread_m; });
  AddHealth(out, runs, start, "health_scan_match", "Scan-match score", "score", "",
            [](const StepDiagnostics& d) { return d.scan_match_score; });
  AddHealth(out, runs, start, "health_inliers", "RANSAC PnP inliers per frame (visual odometry)", "inliers", "",
            [](const StepDiagnostics& d) { return d.inliers >= 0 ? d.inliers : StepDiagnostics::kNaN; });
  AddHealth(out, runs, start, "health_nis", "Normalized innovation squared of the EKF's VO updates", "NIS", "",
            [](const StepDiagnostics& d) { return d.nis; });
  AddHealth(out, runs, start, "health_update_time", "Update time per scan", "update time", "ms",
            [](const StepDiagnostics& d) { return d.update_time_ms; });
  return out;
}

}  // namespace locstudio
