// Strict reader of study.yaml (layout in study_file.h). yaml-cpp's
// exceptions stay in this file; every error names the file and the line.

#include "engine/study/study_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/sha256.h"
#include "engine/core/yaml_keys.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project.h"

namespace locstudio {

namespace fs = std::filesystem;

const std::vector<std::string>& StudyMetricNames() {
  static const std::vector<std::string> names = {
      "ate",    "rmse_xy",          "rmse_yaw",    "cpu_per_update", "real_time_factor",
      "lost_s", "kidnap_recovered", "kidnap_time", "reloc_false"};
  return names;
}

std::string SamplingMethodName(SamplingMethod m) {
  switch (m) {
    case SamplingMethod::kGrid: return "grid";
    case SamplingMethod::kList: return "list";
    case SamplingMethod::kRandom: return "random";
    case SamplingMethod::kLhs: return "lhs";
  }
  return "grid";
}

Expected<std::vector<int>> ParseSeedList(const std::vector<std::string>& items, const std::string& what) {
  std::vector<int> seeds;
  for (const std::string& raw : items) {
    for (std::string_view part : SplitFields(raw, ',')) {
      const std::string item(part);
      const auto dash = item.find('-', 1);
      const auto lo = ParseInt(item.substr(0, dash));
      const auto hi = dash == std::string::npos ? lo : ParseInt(item.substr(dash + 1));
      if (!lo || !hi || *lo < 0 || *hi < *lo || *hi > 2147483647LL || *hi - *lo > 100000) {
        return InvalidArgument(what + ": expected seeds >= 0 as numbers or ranges (e.g. 1-3), got '" + item + "'");
      }
      for (long long s = *lo; s <= *hi; ++s) seeds.push_back(static_cast<int>(s));
    }
  }
  if (seeds.empty()) return InvalidArgument(what + ": give at least one seed");
  std::set<int> seen;
  for (int s : seeds) {
    if (!seen.insert(s).second) return InvalidArgument(what + ": seed " + std::to_string(s) + " is listed twice");
  }
  return seeds;
}

namespace {

class StudyReader {
 public:
  StudyReader(const std::string& file, const LocalizerRegistry& registry) : file_(file), registry_(registry) {}

  Status Error(const YAML::Node& node, const std::string& what) const {
    return ParseError(file_, YamlLine(node), what);
  }

  Status Read(const YAML::Node& root, Study& study) {
    study_ = &study;
    bool have_version = false;
    const Status keys = ForEachYamlKey(
        root, file_, "", [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) -> Status {
          if (key == "schema_version") {
            have_version = true;
            if (!v.IsScalar() || v.Scalar() != "1") return Error(v, "schema_version: expected 1");
          } else if (key == "name") {
            LS_ASSIGN_OR_RETURN(study.name, Scalar(v, "name"));
          } else if (key == "project") {
            LS_ASSIGN_OR_RETURN(std::string p, Scalar(v, "project"));
            study.projects.push_back(ResolvePath(p));
            lines_.projects = YamlLine(k);
          } else if (key == "projects") {
            LS_ASSIGN_OR_RETURN(auto list, Strings(v, "projects"));
            for (const std::string& p : list) study.projects.push_back(ResolvePath(p));
            lines_.projects = YamlLine(k);
          } else if (key == "pipelines") {
            LS_ASSIGN_OR_RETURN(study.pipelines, Strings(v, "pipelines"));
            lines_.pipelines = YamlLine(k);
          } else if (key == "set") {
            LS_ASSIGN_OR_RETURN(study.input_set, Strings(v, "set"));
          } else if (key == "sampling") {
            LS_RETURN_IF_ERROR(Sampling(v));
          } else if (key == "parameters") {
            parameters_node_ = v;
          } else if (key == "seeds") {
            std::vector<std::string> items;
            if (v.IsSequence()) {
              LS_ASSIGN_OR_RETURN(items, Strings(v, "seeds"));
            } else {
              LS_ASSIGN_OR_RETURN(std::string s, Scalar(v, "seeds"));
              items.push_back(s);
            }
            auto seeds = ParseSeedList(items, "seeds");
            if (!seeds.ok()) return Error(v, seeds.status().message());
            study.seeds = *seeds;
          } else if (key == "metrics") {
            LS_ASSIGN_OR_RETURN(study.metrics, Strings(v, "metrics"));
            for (const std::string& m : study.metrics) LS_RETURN_IF_ERROR(CheckMetric(v, m, "metrics"));
          } else if (key == "objectives") {
            LS_RETURN_IF_ERROR(Objectives(v));
          } else {
            return Error(k, "unknown key '" + key +
                                "' (known: schema_version, name, project, projects, pipelines, set, sampling, "
                                "parameters, seeds, metrics, objectives)");
          }
          return Status::Ok();
        });
    if (!keys.ok()) return keys;
    if (!have_version) return Error(root, "schema_version: missing (expected 1)");
    if (study.name.empty()) return Error(root, "name: missing");
    if (study.projects.empty()) return Error(root, "project: missing (give project: or projects:)");
    if (study.pipelines.empty()) return Error(root, "pipelines: missing (the project pipelines the study runs)");
    if (study.seeds.empty()) study.seeds = {1};
    if (study.metrics.empty()) study.metrics = {"ate", "cpu_per_update"};
    LS_RETURN_IF_ERROR(CheckPipelines());
    if (!parameters_node_.IsDefined() || parameters_node_.IsNull()) {
      return Error(root, "parameters: missing (the parameters the study varies)");
    }
    LS_RETURN_IF_ERROR(Parameters(parameters_node_));
    return CheckSampling(root);
  }

 private:
  struct Lines {
    long projects = 0, pipelines = 0, sampling = 0;
  };

  std::string ResolvePath(const std::string& p) const {
    const fs::path path(p);
    if (path.is_absolute() || file_.empty()) return path.lexically_normal().string();
    return (fs::absolute(fs::path(file_)).parent_path() / path).lexically_normal().string();
  }

  Expected<std::string> Scalar(const YAML::Node& v, const std::string& what) const {
    if (!v.IsScalar() || v.Scalar().empty()) return Error(v, what + ": expected a value");
    return v.Scalar();
  }

  Expected<std::vector<std::string>> Strings(const YAML::Node& v, const std::string& what) const {
    if (!v.IsSequence() || v.size() == 0) return Error(v, what + ": expected a list with at least one item");
    std::vector<std::string> out;
    for (const YAML::Node& item : v) {
      LS_ASSIGN_OR_RETURN(std::string s, Scalar(item, what));
      out.push_back(s);
    }
    return out;
  }

  Expected<double> Number(const YAML::Node& v, const std::string& what) const {
    LS_ASSIGN_OR_RETURN(std::string s, Scalar(v, what));
    const auto d = ParseDouble(s);
    if (!d) return Error(v, what + ": expected a number, got '" + s + "'");
    return *d;
  }

  Status CheckMetric(const YAML::Node& v, const std::string& m, const std::string& what) const {
    const auto& names = StudyMetricNames();
    if (std::find(names.begin(), names.end(), m) != names.end()) return Status::Ok();
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    return Error(v, what + ": unknown metric '" + m + "' (known: " + known + ")");
  }

  Status Sampling(const YAML::Node& v) {
    lines_.sampling = YamlLine(v);
    return ForEachYamlKey(
        v, file_, "sampling", [&](const YAML::Node& k, const std::string& key, const YAML::Node& value) -> Status {
          if (key == "method") {
            LS_ASSIGN_OR_RETURN(std::string m, Scalar(value, "sampling.method"));
            if (m == "grid") {
              study_->method = SamplingMethod::kGrid;
            } else if (m == "list") {
              study_->method = SamplingMethod::kList;
            } else if (m == "random") {
              study_->method = SamplingMethod::kRandom;
            } else if (m == "lhs") {
              study_->method = SamplingMethod::kLhs;
            } else {
              return Error(value, "sampling.method: expected grid, list, random or lhs, got '" + m + "'");
            }
          } else if (key == "points") {
            LS_ASSIGN_OR_RETURN(double n, Number(value, "sampling.points"));
            if (n < 1 || n > 1e6 || n != std::floor(n)) {
              return Error(value, "sampling.points: expected a whole number in [1, 1000000]");
            }
            study_->points = static_cast<int>(n);
          } else if (key == "seed") {
            LS_ASSIGN_OR_RETURN(double s, Number(value, "sampling.seed"));
            if (s < 0 || s != std::floor(s) || s > 1e18) {
              return Error(value, "sampling.seed: expected a whole number >= 0");
            }
            study_->sampling_seed = static_cast<std::uint64_t>(s);
          } else {
            return Error(k, "unknown key 'sampling." + key + "' (known: method, points, seed)");
          }
          return Status::Ok();
        });
  }

  Status Objectives(const YAML::Node& v) {
    if (!v.IsSequence() || v.size() == 0) return Error(v, "objectives: expected a list of {metric, goal}");
    for (const YAML::Node& item : v) {
      StudyObjective o;
      bool have_metric = false;
      const Status keys =
          ForEachYamlKey(item, file_, "objectives",
                         [&](const YAML::Node& k, const std::string& key, const YAML::Node& value) -> Status {
                           if (key == "metric") {
                             LS_ASSIGN_OR_RETURN(o.metric, Scalar(value, "objectives.metric"));
                             LS_RETURN_IF_ERROR(CheckMetric(value, o.metric, "objectives.metric"));
                             have_metric = true;
                           } else if (key == "goal") {
                             LS_ASSIGN_OR_RETURN(std::string g, Scalar(value, "objectives.goal"));
                             if (g != "min" && g != "max")
                               return Error(value, "objectives.goal: expected min or max, got '" + g + "'");
                             o.minimize = g == "min";
                           } else {
                             return Error(k, "unknown key 'objectives." + key + "' (known: metric, goal)");
                           }
                           return Status::Ok();
                         });
      if (!keys.ok()) return keys;
      if (!have_metric) return Error(item, "objectives: an objective without its metric");
      study_->objectives.push_back(o);
    }
    return Status::Ok();
  }

  // Every project loads and has every pipeline; their factories give the
  // parameters' field tables (the first project's pipelines).
  Status CheckPipelines() {
    for (const std::string& path : study_->projects) {
      auto project = Project::Load(path, registry_);
      if (!project.ok()) {
        return ParseError(file_, lines_.projects, "project " + path + ": " + project.status().message());
      }
      for (const std::string& name : study_->pipelines) {
        const auto it = std::find_if(project->pipelines.begin(), project->pipelines.end(),
                                     [&](const PipelineSpec& s) { return s.name == name; });
        if (it == project->pipelines.end()) {
          std::string known;
          for (const PipelineSpec& s : project->pipelines) known += (known.empty() ? "" : ", ") + s.name;
          return ParseError(file_, lines_.pipelines,
                            "pipelines: " + path + " has no pipeline '" + name + "' (it has: " + known + ")");
        }
        if (specs_.size() < study_->pipelines.size()) specs_.push_back(*it);
      }
    }
    return Status::Ok();
  }

  // The field of `name` ("section.key") in the studied pipelines (of the
  // first project) that have it; has_field_[i]: whether specs_[i] does.
  Expected<FieldInfo> FindField(const YAML::Node& k, const std::string& name) {
    const auto dot = name.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size()) {
      return Error(k, "parameters: expected section.key (e.g. amcl.laser_z_hit), got '" + name + "'");
    }
    std::optional<FieldInfo> found;
    has_field_.assign(specs_.size(), false);
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      auto factory = MakeConfiguredFactory(registry_, specs_[i], file_);
      if (!factory.ok()) return Error(k, factory.status().message());
      for (const ConfigView& view : (*factory)->Parameters()) {
        if (view.section() != name.substr(0, dot)) continue;
        if (const BoundField* f = view.Find(name.substr(dot + 1))) {
          has_field_[i] = true;
          if (!found) found = *f->info;
        }
      }
    }
    if (found) return *found;
    std::string pipelines;
    for (const std::string& p : study_->pipelines) pipelines += (pipelines.empty() ? "" : ", ") + p;
    return Error(k, "parameters: no studied pipeline (" + pipelines + ") has the parameter '" + name + "'");
  }

  // A value checked by the field's own parser (type, range, choices) and
  // the pipeline's Validate, in every studied pipeline that has the field.
  Status CheckValue(const YAML::Node& v, const StudyParameter& p, const std::string& value) {
    for (std::size_t i = 0; i < specs_.size(); ++i) {
      if (!has_field_[i]) continue;
      PipelineSpec probe = specs_[i];
      probe.Set(p.section, p.key, value);
      auto factory = MakeConfiguredFactory(registry_, probe, file_);
      Status s = factory.ok() ? (*factory)->Validate() : factory.status();
      if (!s.ok()) return Error(v, "parameters." + p.Name() + " = " + value + ": " + s.message());
    }
    return Status::Ok();
  }

  Status Parameter(const YAML::Node& k, const std::string& name, const YAML::Node& v) {
    StudyParameter p;
    p.line = YamlLine(k);
    p.section = name.substr(0, name.find('.'));
    LS_ASSIGN_OR_RETURN(FieldInfo field, FindField(k, name));
    p.key = name.substr(p.section.size() + 1);
    p.integer = field.type == FieldType::kInt;
    const bool numeric = field.type == FieldType::kDouble || field.type == FieldType::kInt;
    LS_RETURN_IF_ERROR(ForEachYamlKey(v, file_, "parameters." + name,
                                      [&](const YAML::Node& kk, const std::string& key, const YAML::Node& value) {
                                        return ParameterKey(kk, key, value, numeric, p);
                                      }));
    if (!p.values.empty() && p.has_range) return Error(k, "parameters." + name + ": give values or a range, not both");
    if (p.values.empty() && !p.has_range) {
      if (!numeric) {
        if (field.has_choices()) {
          p.values = field.choices;
        } else if (field.type == FieldType::kBool) {
          p.values = {"false", "true"};
        } else {
          return Error(k, "parameters." + name + ": a text parameter needs its values");
        }
      } else if (!std::isfinite(field.min) || !std::isfinite(field.max)) {
        return Error(k, "parameters." + name + ": the field has no finite range of its own; give range: [low, high]");
      } else {
        p.has_range = true, p.low = field.min, p.high = field.max;
      }
    }
    if (p.has_range) {
      if (!(p.low <= p.high)) return Error(k, "parameters." + name + ".range: expected low <= high");
      if (p.low < field.min || p.high > field.max) {
        return Error(k, "parameters." + name + ".range: outside the field's own range [" + FormatBound(field.min) +
                            ", " + FormatBound(field.max) + "]");
      }
      if (p.log && !(p.low > 0.0)) return Error(k, "parameters." + name + ": log: true needs a range above 0");
      LS_RETURN_IF_ERROR(CheckValue(v, p, FormatBound(p.low)));
      LS_RETURN_IF_ERROR(CheckValue(v, p, FormatBound(p.high)));
    }
    for (const std::string& value : p.values) LS_RETURN_IF_ERROR(CheckValue(v, p, value));
    if (p.steps > 0 && !p.has_range) return Error(k, "parameters." + name + ".steps: only with a range");
    for (const StudyParameter& q : study_->parameters) {
      if (q.Name() == p.Name()) return Error(k, "parameters: '" + name + "' is listed twice");
    }
    study_->parameters.push_back(std::move(p));
    return Status::Ok();
  }

  Status ParameterKey(const YAML::Node& k, const std::string& key, const YAML::Node& value, bool numeric,
                      StudyParameter& p) {
    const std::string what = "parameters." + p.section + "." + p.key + "." + key;
    if (key == "values") {
      LS_ASSIGN_OR_RETURN(p.values, Strings(value, what));
    } else if (key == "range") {
      if (!numeric) return Error(k, what + ": only a number parameter has a range (give values)");
      if (!value.IsSequence() || value.size() != 2) return Error(value, what + ": expected [low, high]");
      LS_ASSIGN_OR_RETURN(p.low, Number(value[0], what));
      LS_ASSIGN_OR_RETURN(p.high, Number(value[1], what));
      p.has_range = true;
    } else if (key == "steps") {
      LS_ASSIGN_OR_RETURN(double n, Number(value, what));
      if (n < 1 || n > 10000 || n != std::floor(n))
        return Error(value, what + ": expected a whole number in [1, 10000]");
      p.steps = static_cast<int>(n);
    } else if (key == "log") {
      LS_ASSIGN_OR_RETURN(std::string s, Scalar(value, what));
      if (s != "true" && s != "false") return Error(value, what + ": expected true or false");
      p.log = s == "true";
    } else {
      return Error(k, "unknown key '" + what + "' (known: values, range, steps, log)");
    }
    return Status::Ok();
  }

  Status Parameters(const YAML::Node& v) {
    if (!v.IsMap() || v.size() == 0) return Error(v, "parameters: expected a mapping of section.key: {values|range}");
    return ForEachYamlKey(v, file_, "parameters",
                          [&](const YAML::Node& k, const std::string& name, const YAML::Node& value) -> Status {
                            return Parameter(k, name, value);
                          });
  }

  Status CheckSampling(const YAML::Node& root) {
    const long line = lines_.sampling != 0 ? lines_.sampling : YamlLine(root);
    const std::string method = SamplingMethodName(study_->method);
    if (study_->method == SamplingMethod::kRandom || study_->method == SamplingMethod::kLhs) {
      if (study_->points < 1) return ParseError(file_, line, "sampling.points: " + method + " needs how many points");
      return Status::Ok();
    }
    if (study_->points != 0) {
      return ParseError(file_, line, "sampling.points: only for random and lhs (" + method + " makes its own)");
    }
    std::size_t list_size = 0;
    for (const StudyParameter& p : study_->parameters) {
      if (study_->method == SamplingMethod::kGrid && p.has_range && p.steps == 0) {
        return ParseError(file_, p.line, "parameters." + p.Name() + ": a grid over a range needs steps");
      }
      if (study_->method == SamplingMethod::kList) {
        if (p.values.empty()) return ParseError(file_, p.line, "parameters." + p.Name() + ": a list needs values");
        if (list_size != 0 && p.values.size() != list_size) {
          return ParseError(file_, p.line,
                            "parameters." + p.Name() + ": " + std::to_string(p.values.size()) +
                                " values where the other lists have " + std::to_string(list_size));
        }
        list_size = p.values.size();
      }
    }
    return Status::Ok();
  }

  static std::string FormatBound(double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return buf;
  }

  std::string file_;
  const LocalizerRegistry& registry_;
  Study* study_ = nullptr;
  Lines lines_;
  YAML::Node parameters_node_;
  std::vector<PipelineSpec> specs_;  // the studied pipelines of the first project
  std::vector<bool> has_field_;      // of the parameter being read, per specs_ entry
};

}  // namespace

Expected<Study> ParseStudy(const std::string& text, const std::string& file, const LocalizerRegistry& registry) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, std::string("not valid YAML: ") + e.msg);
  }
  if (!root.IsMap()) return ParseError(file, 1, "expected a mapping (schema_version, name, project, ...)");
  Study study;
  study.file = file.empty() ? "" : fs::absolute(fs::path(file)).lexically_normal().string();
  study.sha256 = Sha256Hex(text);
  try {
    StudyReader reader(file, registry);
    LS_RETURN_IF_ERROR(reader.Read(root, study));
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.msg);
  }
  return study;
}

Expected<Study> LoadStudy(const std::string& path, const LocalizerRegistry& registry) {
  LS_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseStudy(text, path, registry);
}

}  // namespace locstudio
