// Named metrics of a run, metrics.json reading, and report comparison.

#include "engine/report/metrics.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/file_util.h"
#include "engine/eval/eval_report.h"
#include "engine/io/csv_row.h"

namespace locstudio {

std::vector<Metric> MetricsOf(const PipelineRun& run) {
  std::vector<Metric> m;
  if (run.evaluation) {
    const EvaluationResult& e = *run.evaluation;
    m.push_back({"ate_rmse_m", "ATE RMSE", "m", e.ate.translation_m.rmse, true, true});
    m.push_back({"ate_mean_m", "ATE mean", "m", e.ate.translation_m.mean, true, true});
    m.push_back({"ate_max_m", "ATE max", "m", e.ate.translation_m.max, true, true});
    m.push_back({"ate_rot_rmse_deg", "ATE rotation RMSE", "deg", e.ate.rotation_deg.rmse, true, true});
    m.push_back({"rpe_rmse_m", "RPE RMSE", "m", e.rpe.translation_m.rmse, true, true});
    if (e.drift_10m_m.count > 0) {
      m.push_back({"drift_10m_mean_m", "drift per 10 m", "m", e.drift_10m_m.mean, true, true});
    }
    if (e.gt_points && e.gt_points->matched > 0) {
      m.push_back({"gt_rmse_x_m", "GT-point RMSE x", "m", e.gt_points->rmse_x_m, true, true});
      m.push_back({"gt_rmse_y_m", "GT-point RMSE y", "m", e.gt_points->rmse_y_m, true, true});
      m.push_back({"gt_rmse_yaw_deg", "GT-point RMSE θ", "deg", e.gt_points->rmse_yaw_deg, true, true});
      m.push_back({"gt_rmse_xy_m", "GT-point RMSE xy", "m", e.gt_points->rmse_xy_m, true, true});
    }
  }
  const RunTimings& t = run.run.timings;
  m.push_back({"update_median_ms", "update median", "ms", t.update_median_ms, true, false});
  m.push_back({"update_p95_ms", "update p95", "ms", t.update_p95_ms, true, false});
  m.push_back({"cpu_s", "CPU", "s", t.cpu_s, true, false});
  m.push_back({"real_time_factor", "real-time factor", "x", t.real_time_factor, false, false});
  m.push_back({"poses", "poses", "", static_cast<double>(run.run.trajectory.size()), false, false});
  if (const auto v = VisualHealthOf(run.run.diagnostics)) {
    m.push_back({"tracking_failed_pct", "tracking failed", "%", v->failed_pct, true, true});
    m.push_back({"tracking_failed_longest_s", "longest tracking failure", "s", v->longest_failure_s, true, true});
    m.push_back({"inliers_median", "RANSAC inliers (median)", "", v->inliers_median, false, false});
    if (v->nis_updates > 0) m.push_back({"nis_mean", "NIS mean", "", v->nis_mean, true, false});
  }
  return m;
}

std::optional<VisualHealth> VisualHealthOf(const std::vector<StepDiagnostics>& steps) {
  VisualHealth v;
  std::vector<double> features, matches, inliers, iterations;
  double nis_sum = 0.0;
  Timestamp failed_since = -1;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const StepDiagnostics& d = steps[i];
    if (d.features < 0 && !std::isfinite(d.nis)) continue;
    ++v.steps;
    if (d.features >= 0) features.push_back(d.features);
    if (d.matches >= 0) matches.push_back(d.matches);
    if (d.inliers >= 0) inliers.push_back(d.inliers);
    if (d.ransac_iterations >= 0) iterations.push_back(d.ransac_iterations);
    if (std::isfinite(d.nis)) nis_sum += d.nis, ++v.nis_updates;
    if (d.tracking_failed) {
      ++v.failed;
      if (failed_since < 0) failed_since = d.stamp, ++v.failure_stretches;
    }
    // A stretch lasts until the next step that tracks (or the last step).
    const bool ends = failed_since >= 0 && (!d.tracking_failed || i + 1 == steps.size());
    if (ends) {
      v.longest_failure_s = std::max(v.longest_failure_s, StampToSeconds(d.stamp - failed_since));
      failed_since = -1;
    }
  }
  if (v.steps == 0) return std::nullopt;
  auto median = [](std::vector<double> x) {
    if (x.empty()) return std::nan("");
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
    return x[x.size() / 2];
  };
  v.failed_pct = 100.0 * static_cast<double>(v.failed) / static_cast<double>(v.steps);
  v.features_median = median(features);
  v.matches_median = median(matches);
  v.inliers_median = median(inliers);
  v.ransac_iterations_median = median(iterations);
  v.nis_mean = v.nis_updates > 0 ? nis_sum / static_cast<double>(v.nis_updates) : std::nan("");
  return v;
}

std::string MetricsCsv(const std::vector<const PipelineRun*>& runs) {
  std::string csv = "pipeline,metric,unit,count,rmse,mean,median,std,min,max,sse\n";
  for (const PipelineRun* run : runs) {
    if (run == nullptr || !run->evaluation) continue;
    const std::string name = QuoteCsvField(run->spec.name);
    const std::string table = ToCsvTable(*run->evaluation);
    std::size_t pos = table.find('\n');  // skip the header
    while (pos != std::string::npos && pos + 1 < table.size()) {
      const std::size_t end = table.find('\n', pos + 1);
      csv += name + "," + table.substr(pos + 1, end - pos - 1) + "\n";
      pos = end;
    }
  }
  return csv;
}

Expected<std::vector<PipelineMetrics>> ReadMetricsJson(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return ParseError(path, 0, std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("pipelines") || !j["pipelines"].is_array()) {
    return ParseError(path, 0, "expected {\"pipelines\": [...]} (a locstudio report's metrics.json)");
  }
  std::vector<PipelineMetrics> out;
  for (const auto& p : j["pipelines"]) {
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string() || !p.contains("metrics") ||
        !p["metrics"].is_object()) {
      return ParseError(path, 0, "each pipeline needs \"name\" and \"metrics\"");
    }
    PipelineMetrics pm;
    pm.pipeline = p["name"].get<std::string>();
    for (const auto& [key, value] : p["metrics"].items()) {
      if (!value.is_number()) continue;
      Metric metric;
      metric.key = key;
      metric.value = value.get<double>();
      pm.metrics.push_back(metric);
    }
    out.push_back(std::move(pm));
  }
  return out;
}

Comparison CompareMetrics(const std::vector<PipelineMetrics>& old_metrics,
                          const std::vector<PipelineMetrics>& new_metrics, const std::string& old_dir) {
  Comparison c;
  c.old_dir = old_dir;
  for (const auto& o : old_metrics) {
    bool found = false;
    for (const auto& n : new_metrics) found = found || n.pipeline == o.pipeline;
    if (!found) c.only_old.push_back(o.pipeline);
  }
  for (const auto& n : new_metrics) {
    const PipelineMetrics* o = nullptr;
    for (const auto& x : old_metrics) {
      if (x.pipeline == n.pipeline) o = &x;
    }
    if (o == nullptr) {
      c.only_new.push_back(n.pipeline);
      continue;
    }
    for (const auto& m : n.metrics) {
      for (const auto& om : o->metrics) {
        if (om.key != m.key) continue;
        MetricDiff d;
        d.pipeline = n.pipeline;
        d.key = m.key;
        d.unit = m.unit;
        d.old_value = om.value;
        d.new_value = m.value;
        d.delta = m.value - om.value;
        d.delta_pct = om.value != 0.0 ? 100.0 * d.delta / std::abs(om.value) : (d.delta == 0.0 ? 0.0 : 100.0);
        const double tolerance = 1e-12 * std::max(1.0, std::abs(om.value));
        if (std::abs(d.delta) > tolerance) {
          d.better = m.lower_is_better ? d.delta < 0 : d.delta > 0;
          d.worse = !d.better;
        }
        d.accuracy = m.accuracy;
        c.diffs.push_back(d);
      }
    }
  }
  return c;
}

std::vector<std::string> Regressions(const Comparison& comparison, double pct) {
  std::vector<std::string> out;
  for (const auto& d : comparison.diffs) {
    if (!d.accuracy || !d.worse || std::abs(d.delta_pct) <= pct) continue;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s %s: %.6g -> %.6g %s (%+.1f %%)", d.pipeline.c_str(), d.key.c_str(), d.old_value,
                  d.new_value, d.unit.c_str(), d.delta_pct);
    out.push_back(buf);
  }
  return out;
}

std::string ComparisonJson(const Comparison& comparison, double regression_pct) {
  nlohmann::ordered_json j;
  j["old_report"] = comparison.old_dir;
  j["regression_threshold_pct"] = regression_pct;
  j["diffs"] = nlohmann::ordered_json::array();
  for (const auto& d : comparison.diffs) {
    j["diffs"].push_back({{"pipeline", d.pipeline},
                          {"metric", d.key},
                          {"unit", d.unit},
                          {"old", d.old_value},
                          {"new", d.new_value},
                          {"delta", d.delta},
                          {"delta_pct", d.delta_pct},
                          {"verdict", d.better ? "better" : (d.worse ? "worse" : "same")},
                          {"accuracy", d.accuracy}});
  }
  j["only_in_old"] = comparison.only_old;
  j["only_in_new"] = comparison.only_new;
  j["regressions"] = Regressions(comparison, regression_pct < 0 ? 0.0 : regression_pct);
  return j.dump(2) + "\n";
}

}  // namespace locstudio
