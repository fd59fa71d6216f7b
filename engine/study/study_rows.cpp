#include "engine/study/study_rows.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "engine/io/csv_row.h"

namespace locstudio {

namespace {

std::string Number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

Status RowError(const std::string& file, long line, const std::string& what) {
  return ParseError(file, line, "expected a study row (" + what + ")");
}

Expected<StudyRow> RowFromJson(const nlohmann::json& j, const std::string& file, long line) {
  if (!j.is_object()) return RowError(file, line, "a JSON object");
  StudyRow r;
  const auto need = [&](const char* key, auto pred) { return j.contains(key) && pred(j[key]); };
  const auto is_int = [](const nlohmann::json& v) { return v.is_number_integer(); };
  const auto is_str = [](const nlohmann::json& v) { return v.is_string(); };
  if (!need("point", is_int) || !need("seed", is_int)) return RowError(file, line, "integer point and seed");
  if (!need("project", is_str) || !need("pipeline", is_str) || !need("run_key", is_str)) {
    return RowError(file, line, "project, pipeline and run_key as strings");
  }
  if (!need("ok", [](const nlohmann::json& v) { return v.is_boolean(); })) return RowError(file, line, "ok");
  r.point = j["point"].get<int>();
  r.seed = j["seed"].get<int>();
  r.project = j["project"].get<std::string>();
  r.pipeline = j["pipeline"].get<std::string>();
  r.run_key = j["run_key"].get<std::string>();
  r.ok = j["ok"].get<bool>();
  if (j.contains("error") && j["error"].is_string()) r.error = j["error"].get<std::string>();
  if (j.contains("wall_s") && j["wall_s"].is_number()) r.wall_s = j["wall_s"].get<double>();
  if (!j.contains("params") || !j["params"].is_array()) return RowError(file, line, "params as a list");
  for (const auto& p : j["params"]) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string()) {
      return RowError(file, line, "params as [name, value] pairs");
    }
    r.params.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
  }
  if (!j.contains("metrics") || !j["metrics"].is_object()) return RowError(file, line, "metrics as an object");
  for (const auto& [key, value] : j["metrics"].items()) {
    if (!value.is_number()) return RowError(file, line, "metric " + key + " as a number");
    r.metrics[key] = value.get<double>();
  }
  return r;
}

}  // namespace

double StudyRow::Metric(const std::string& name) const {
  const auto it = metrics.find(name);
  return it == metrics.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

bool IsTimingMetric(const std::string& name) { return name == "cpu_per_update" || name == "real_time_factor"; }

std::string StudyRowJson(const StudyRow& r) {
  nlohmann::ordered_json j;
  j["point"] = r.point;
  j["project"] = r.project;
  j["pipeline"] = r.pipeline;
  j["seed"] = r.seed;
  j["params"] = nlohmann::ordered_json::array();
  for (const auto& [name, value] : r.params) j["params"].push_back({name, value});
  j["metrics"] = nlohmann::ordered_json::object();
  for (const std::string& name : StudyMetricNames()) {
    const auto it = r.metrics.find(name);
    if (it != r.metrics.end() && std::isfinite(it->second)) j["metrics"][name] = it->second;
  }
  j["ok"] = r.ok;
  j["error"] = r.error;
  j["run_key"] = r.run_key;
  j["wall_s"] = r.wall_s;
  return j.dump();
}

Expected<std::vector<StudyRow>> ParseStudyRows(const std::string& text, const std::string& file, long* dropped_line) {
  std::vector<StudyRow> rows;
  if (dropped_line != nullptr) *dropped_line = 0;
  std::size_t pos = 0;
  long line = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line;
    if (end == std::string::npos) {  // no newline: cut short by a kill while it was written
      if (dropped_line != nullptr) *dropped_line = line;
      break;
    }
    const std::string one = text.substr(pos, end - pos);
    pos = end + 1;
    if (one.find_first_not_of(" \t\r") == std::string::npos) continue;
    const nlohmann::json j = nlohmann::json::parse(one, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return RowError(file, line, "one JSON object per line");
    LS_ASSIGN_OR_RETURN(StudyRow row, RowFromJson(j, file, line));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string StudyRowsCsv(const Study& study, const std::vector<StudyRow>& rows) {
  std::string out = "point,project,pipeline,seed";
  for (const StudyParameter& p : study.parameters) out += "," + QuoteCsvField(p.Name());
  for (const std::string& m : StudyMetricNames()) out += "," + m;
  out += ",ok,error,run_key\n";
  for (const StudyRow& r : rows) {
    out += std::to_string(r.point) + "," + QuoteCsvField(r.project) + "," + QuoteCsvField(r.pipeline) + "," +
           std::to_string(r.seed);
    for (const StudyParameter& p : study.parameters) {
      const auto it =
          std::find_if(r.params.begin(), r.params.end(), [&](const auto& kv) { return kv.first == p.Name(); });
      out += "," + (it == r.params.end() ? std::string() : QuoteCsvField(it->second));
    }
    for (const std::string& m : StudyMetricNames()) {
      const double v = r.Metric(m);
      out += "," + (std::isfinite(v) ? Number(v) : std::string());
    }
    out += std::string(",") + (r.ok ? "1" : "0") + "," + QuoteCsvField(r.error) + "," + r.run_key + "\n";
  }
  return out;
}

void SortStudyRows(const Study& study, std::vector<StudyRow>& rows) {
  const auto project_index = [&](const std::string& name) {
    for (std::size_t i = 0; i < study.projects.size(); ++i) {
      const std::filesystem::path base = std::filesystem::path(study.file).parent_path();
      if (std::filesystem::path(study.projects[i]).lexically_relative(base).string() == name) return i;
    }
    return study.projects.size();
  };
  const auto seed_index = [&](int seed) {
    return static_cast<std::size_t>(std::find(study.seeds.begin(), study.seeds.end(), seed) - study.seeds.begin());
  };
  const auto pipeline_index = [&](const std::string& p) {
    return static_cast<std::size_t>(std::find(study.pipelines.begin(), study.pipelines.end(), p) -
                                    study.pipelines.begin());
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const StudyRow& a, const StudyRow& b) {
    const auto ka = std::make_tuple(project_index(a.project), seed_index(a.seed), a.point, pipeline_index(a.pipeline));
    const auto kb = std::make_tuple(project_index(b.project), seed_index(b.seed), b.point, pipeline_index(b.pipeline));
    return ka < kb;
  });
}

bool SameResults(const std::vector<StudyRow>& a, const std::vector<StudyRow>& b, std::string* difference) {
  const auto say = [&](const std::string& s) {
    if (difference != nullptr) *difference = s;
    return false;
  };
  if (a.size() != b.size()) return say(std::to_string(a.size()) + " rows against " + std::to_string(b.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const StudyRow &x = a[i], &y = b[i];
    const std::string where = "row " + std::to_string(i + 1) + " (point " + std::to_string(x.point) + ", " + x.project +
                              ", " + x.pipeline + ", seed " + std::to_string(x.seed) + ")";
    if (x.point != y.point || x.project != y.project || x.pipeline != y.pipeline || x.seed != y.seed ||
        x.params != y.params || x.run_key != y.run_key) {
      return say(where + ": another run");
    }
    if (x.ok != y.ok || x.error != y.error) return say(where + ": ok/error differ");
    for (const std::string& m : StudyMetricNames()) {
      if (IsTimingMetric(m)) continue;
      const double u = x.Metric(m), v = y.Metric(m);
      if (std::isnan(u) && std::isnan(v)) continue;
      if (!(u == v)) return say(where + ": " + m + " " + Number(u) + " against " + Number(v));
    }
  }
  return true;
}

}  // namespace locstudio
