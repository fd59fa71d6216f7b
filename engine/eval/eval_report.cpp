#include "engine/eval/eval_report.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace locstudio {

namespace {

using Json = nlohmann::ordered_json;

double Seconds(Timestamp stamp) { return StampToSeconds(stamp); }

// {"rmse<suffix>", "mean<suffix>", ..., "max<suffix>"}
void AddStats(const ErrorStats& s, const std::string& suffix, Json* j) {
  (*j)["rmse" + suffix] = s.rmse;
  (*j)["mean" + suffix] = s.mean;
  (*j)["median" + suffix] = s.median;
  (*j)["std" + suffix] = s.std;
  (*j)["min" + suffix] = s.min;
  (*j)["max" + suffix] = s.max;
}

// {"pairs", "rmse_m", ..., "sse_m2", "rotation_deg": {"rmse", ...}}
Json ErrorsJson(std::size_t pairs, const ErrorStats& translation, const ErrorStats& rotation) {
  Json j;
  j["pairs"] = pairs;
  AddStats(translation, "_m", &j);
  j["sse_m2"] = translation.sse;
  Json rot = Json::object();
  AddStats(rotation, "", &rot);
  j["rotation_deg"] = std::move(rot);
  return j;
}

Json TableJson(const ErrorTable& t) {
  return Json{{"max", t.max}, {"mean", t.mean}, {"rms", t.rms}, {"sse", t.sse}, {"count", t.count}};
}

std::vector<double> StampsSeconds(const std::vector<Timestamp>& stamps) {
  std::vector<double> s;
  s.reserve(stamps.size());
  for (Timestamp t : stamps) s.push_back(Seconds(t));
  return s;
}

std::string Fixed(double v, int decimals = 6) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

struct MetricRow {
  std::string label;  // "ATE [m]"
  std::string key;    // "ate_translation"
  std::string unit;
  std::size_t count;
  ErrorStats stats;
};

std::vector<MetricRow> MetricRows(const EvaluationResult& r) {
  return {{"ATE [m]", "ate_translation", "m", r.ate.pairs, r.ate.translation_m},
          {"ATE rot [deg]", "ate_rotation", "deg", r.ate.pairs, r.ate.rotation_deg},
          {"RPE trans [m]", "rpe_translation", "m", r.rpe.pairs, r.rpe.translation_m},
          {"RPE rot [deg]", "rpe_rotation", "deg", r.rpe.pairs, r.rpe.rotation_deg}};
}

std::vector<std::string> StatCells(const MetricRow& m) {
  return {std::to_string(m.count), Fixed(m.stats.rmse), Fixed(m.stats.mean), Fixed(m.stats.median),
          Fixed(m.stats.std),      Fixed(m.stats.min),  Fixed(m.stats.max)};
}

std::vector<std::string> TableCells(const ErrorTable& t) {
  return {std::to_string(t.count), Fixed(t.max), Fixed(t.mean), Fixed(t.rms), Fixed(t.sse)};
}

std::string MarkdownRow(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const std::string& c : cells) s += " " + c + " |";
  return s + "\n";
}

std::string MarkdownHeader(const std::vector<std::string>& cells) {
  std::string s = MarkdownRow(cells) + "|";
  for (std::size_t i = 0; i < cells.size(); ++i) s += "---|";
  return s + "\n";
}

std::string LatexEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '%' || c == '&' || c == '#' || c == '$' || c == '{' || c == '}') out += '\\';
    out += c;
  }
  return out;
}

std::string LatexRow(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i) s += (i > 0 ? " & " : "") + cells[i];
  return s + " \\\\\n";
}

std::string LatexTable(const std::string& caption, const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string s = "\\begin{table}[ht]\n\\centering\n\\caption{" + LatexEscape(caption) + "}\n\\begin{tabular}{l";
  s += std::string(header.size() - 1, 'r') + "}\n\\hline\n" + LatexRow(header) + "\\hline\n";
  for (const auto& row : rows) s += LatexRow(row);
  return s + "\\hline\n\\end{tabular}\n\\end{table}\n";
}

std::string Title(const EvaluationResult& r) {
  return (r.est_name.empty() ? std::string("estimate") : r.est_name) + " vs " +
         (r.gt_name.empty() ? std::string("ground truth") : r.gt_name);
}

}  // namespace

std::string ToJson(const EvaluationResult& r, bool include_per_pair) {
  Json j;
  j["gt"] = r.gt_name;
  j["estimate"] = r.est_name;
  const EvaluationConfig& c = r.config;
  j["config"] = Json{{"align", c.align},
                     {"align_first_n", c.align_first_n},
                     {"max_difference_s", c.max_difference_s},
                     {"offset_s", c.offset_s},
                     {"rpe_delta", c.rpe_delta},
                     {"rpe_delta_unit", c.rpe_delta_unit},
                     {"gt_point_max_difference_s", c.gt_point_max_difference_s}};

  Json ate = ErrorsJson(r.ate.pairs, r.ate.translation_m, r.ate.rotation_deg);
  const Pose3& T = r.ate.alignment.T_gt_est;
  ate["alignment"] = Json{{"mode", c.align},
                          {"points_used", r.ate.alignment.points_used},
                          {"scale", r.ate.alignment.scale},
                          {"translation_m", {T.translation().x(), T.translation().y(), T.translation().z()}},
                          {"rotation_xyzw", {T.rotation().x(), T.rotation().y(), T.rotation().z(), T.rotation().w()}}};
  if (include_per_pair) {
    ate["stamps_s"] = StampsSeconds(r.ate.stamps);
    ate["errors_m"] = r.ate.errors_m;
  }
  j["ate"] = std::move(ate);

  Json rpe = ErrorsJson(r.rpe.pairs, r.rpe.translation_m, r.rpe.rotation_deg);
  rpe["delta"] = c.rpe_delta;
  rpe["delta_unit"] = c.rpe_delta_unit;
  if (include_per_pair) {
    rpe["stamps_s"] = StampsSeconds(r.rpe.stamps);
    rpe["translation_errors_m"] = r.rpe.translation_errors_m;
    rpe["rotation_errors_deg"] = r.rpe.rotation_errors_deg;
  }
  j["rpe"] = std::move(rpe);
  if (r.drift_10m_m.count > 0) {
    j["drift_10m"] = {{"segments", r.drift_10m_m.count},
                      {"mean_m", r.drift_10m_m.mean},
                      {"rmse_m", r.drift_10m_m.rmse},
                      {"max_m", r.drift_10m_m.max}};
  }
  j["ate_table"] = TableJson(r.ate_table);
  j["rpe_table"] = TableJson(r.rpe_table);

  if (r.gt_points) {
    const GtPointsResult& g = *r.gt_points;
    Json points = Json::array();
    for (const GtPointError& p : g.points) {
      points.push_back(Json{{"name", p.name},
                            {"stamp_s", Seconds(p.stamp)},
                            {"matched", p.matched},
                            {"dx_m", p.dx_m},
                            {"dy_m", p.dy_m},
                            {"dyaw_deg", p.dyaw_deg},
                            {"est_x_m", p.est_x_m},
                            {"est_y_m", p.est_y_m},
                            {"est_yaw_rad", p.est_yaw_rad}});
    }
    j["gt_points"] = Json{{"count", g.points.size()},   {"matched", g.matched},           {"rmse_x_m", g.rmse_x_m},
                          {"rmse_y_m", g.rmse_y_m},     {"rmse_yaw_deg", g.rmse_yaw_deg}, {"rmse_xy_m", g.rmse_xy_m},
                          {"points", std::move(points)}};
  }
  return j.dump(2) + "\n";
}

std::string ToMarkdownTable(const EvaluationResult& r) {
  std::string s = "**" + Title(r) + "** (align " + r.config.align + ", RPE delta " + Fixed(r.config.rpe_delta, 3) +
                  " " + r.config.rpe_delta_unit + ")\n\n";
  s += MarkdownHeader({"metric", "pairs", "rmse", "mean", "median", "std", "min", "max"});
  for (const MetricRow& m : MetricRows(r)) {
    std::vector<std::string> cells = StatCells(m);
    cells.insert(cells.begin(), m.label);
    s += MarkdownRow(cells);
  }
  s += "\n" + MarkdownHeader({"errors", "count", "MAX", "MEAN", "RMS", "SSE"});
  for (const auto& [label, table] : {std::pair{"RPE trans [m]", r.rpe_table}, std::pair{"ATE [m]", r.ate_table}}) {
    std::vector<std::string> cells = TableCells(table);
    cells.insert(cells.begin(), label);
    s += MarkdownRow(cells);
  }
  if (r.gt_points) {
    const GtPointsResult& g = *r.gt_points;
    s += "\n" + MarkdownHeader({"GT point", "stamp [s]", "dx [m]", "dy [m]", "dyaw [deg]"});
    for (const GtPointError& p : g.points) {
      if (p.matched) {
        s += MarkdownRow({p.name, FormatSeconds(p.stamp, 3), Fixed(p.dx_m, 4), Fixed(p.dy_m, 4), Fixed(p.dyaw_deg, 3)});
      } else {
        s += MarkdownRow({p.name, FormatSeconds(p.stamp, 3), "–", "–", "–"});
      }
    }
    s += MarkdownRow({"**RMSE** (" + std::to_string(g.matched) + " of " + std::to_string(g.points.size()) + ")", "",
                      Fixed(g.rmse_x_m, 4), Fixed(g.rmse_y_m, 4), Fixed(g.rmse_yaw_deg, 3)});
    s += "\nRMSE xy: " + Fixed(g.rmse_xy_m, 4) + " m\n";
  }
  return s;
}

std::string ToCsvTable(const EvaluationResult& r) {
  std::string s = "metric,unit,count,rmse,mean,median,std,min,max,sse\n";
  for (const MetricRow& m : MetricRows(r)) {
    const ErrorStats& st = m.stats;
    s += m.key + "," + m.unit + "," + std::to_string(m.count);
    for (double v : {st.rmse, st.mean, st.median, st.std, st.min, st.max, st.sse}) s += "," + Fixed(v, 9);
    s += "\n";
  }
  if (r.gt_points) {
    const GtPointsResult& g = *r.gt_points;
    const std::string n = std::to_string(g.matched);
    s += "gt_point_x,m," + n + "," + Fixed(g.rmse_x_m, 9) + ",,,,,,\n";
    s += "gt_point_y,m," + n + "," + Fixed(g.rmse_y_m, 9) + ",,,,,,\n";
    s += "gt_point_yaw,deg," + n + "," + Fixed(g.rmse_yaw_deg, 9) + ",,,,,,\n";
    s += "gt_point_xy,m," + n + "," + Fixed(g.rmse_xy_m, 9) + ",,,,,,\n";
  }
  return s;
}

std::string ToLatexTable(const EvaluationResult& r) {
  std::vector<std::vector<std::string>> rows;
  for (const MetricRow& m : MetricRows(r)) {
    std::vector<std::string> cells = StatCells(m);
    cells.insert(cells.begin(), m.label);
    rows.push_back(std::move(cells));
  }
  std::string s = LatexTable(Title(r), {"metric", "pairs", "rmse", "mean", "median", "std", "min", "max"}, rows);
  rows.clear();
  for (const auto& [label, table] : {std::pair{"RPE trans [m]", r.rpe_table}, std::pair{"ATE [m]", r.ate_table}}) {
    std::vector<std::string> cells = TableCells(table);
    cells.insert(cells.begin(), label);
    rows.push_back(std::move(cells));
  }
  s += "\n" + LatexTable(Title(r) + ": MAX / MEAN / RMS / SSE", {"errors", "count", "MAX", "MEAN", "RMS", "SSE"}, rows);
  if (r.gt_points) {
    rows.clear();
    for (const GtPointError& p : r.gt_points->points) {
      if (p.matched) {
        rows.push_back({LatexEscape(p.name), Fixed(p.dx_m, 4), Fixed(p.dy_m, 4), Fixed(p.dyaw_deg, 3)});
      } else {
        rows.push_back({LatexEscape(p.name), "--", "--", "--"});
      }
    }
    rows.push_back({"RMSE", Fixed(r.gt_points->rmse_x_m, 4), Fixed(r.gt_points->rmse_y_m, 4),
                    Fixed(r.gt_points->rmse_yaw_deg, 3)});
    s += "\n" + LatexTable(Title(r) + ": ground-truth points", {"point", "dx [m]", "dy [m]", "dyaw [deg]"}, rows);
  }
  return s;
}

}  // namespace locstudio
