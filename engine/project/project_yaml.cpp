// Strict reader of project.yaml (layout in project.h). yaml-cpp's exceptions
// stay in this file; every error names the file and the line.

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/yaml_keys.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project.h"

namespace locstudio {

namespace {

class ProjectReader {
 public:
  explicit ProjectReader(const std::string& file) : file_(file) {}

  Status Error(const YAML::Node& node, const std::string& what) const {
    return ParseError(file_, YamlLine(node), what);
  }

  // fn(key_node, key, value) per entry (ForEachYamlKey).
  template <typename Fn>
  Status ForEachKey(const YAML::Node& node, const std::string& name, Fn&& fn) const {
    return ForEachYamlKey(node, file_, name, fn);
  }

  // A flat section through its field table; `extra` handles keys the table
  // does not have (returns false when it does not know the key either).
  template <typename C, typename Extra>
  Status Flat(const YAML::Node& node, const std::string& section, C& config, Extra&& extra) const {
    if (node.IsNull()) return Status::Ok();
    ConfigView view = Bind(section, config);
    if (Status flat_status =
            ForEachKey(node, section,
                       [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) -> Status {
                         if (view.Find(key) == nullptr) {
                           bool handled = false;
                           LS_RETURN_IF_ERROR(extra(key, v, &handled));
                           if (handled) return Status::Ok();
                           std::string known;
                           for (const auto& f : view.fields()) known += (known.empty() ? "" : ", ") + f.info->key;
                           return Error(k, "unknown key '" + section + "." + key + "' (known: " + known + ")");
                         }
                         if (!v.IsScalar()) return Error(v, section + "." + key + ": expected a single value");
                         Status s = view.SetFromText(key, v.Scalar());
                         if (!s.ok()) return Error(k, s.message());
                         return Status::Ok();
                       });
        !flat_status.ok()) {
      return flat_status;
    }
    Status s = config.Validate();
    if (!s.ok()) return Error(node, section + "." + s.message());
    return Status::Ok();
  }

  template <typename C>
  Status Flat(const YAML::Node& node, const std::string& section, C& config) const {
    return Flat(node, section, config, [](const std::string&, const YAML::Node&, bool*) { return Status::Ok(); });
  }

  // The line of `key` in the mapping `node` (`fallback` when absent).
  static long KeyLine(const YAML::Node& node, const char* key, long fallback) {
    if (!node.IsMap()) return fallback;
    for (const auto& entry : node) {
      if (entry.first.IsScalar() && entry.first.Scalar() == key) return YamlLine(entry.first);
    }
    return fallback;
  }

  Expected<std::string> Text(const YAML::Node& node, const std::string& name) const {
    if (!node.IsScalar()) return Error(node, name + ": expected a single value");
    return node.Scalar();
  }

  Expected<PipelineSpec> Pipeline(const YAML::Node& node, std::size_t index) const {
    PipelineSpec spec;
    spec.name.clear();
    const std::string where = "pipelines[" + std::to_string(index) + "]";
    if (Status pipeline_status = ForEachKey(
            node, where,
            [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) -> Status {
              if (key == "name") {
                LS_ASSIGN_OR_RETURN(spec.name, Text(v, where + ".name"));
              } else if (key == "pipeline") {
                LS_ASSIGN_OR_RETURN(spec.pipeline, Text(v, where + ".pipeline"));
              } else if (key == "seed") {
                const auto seed = v.IsScalar() ? ParseInt(v.Scalar()) : std::nullopt;
                if (!seed || *seed < 0) return Error(v, where + ".seed: expected a non-negative integer");
                spec.seed = static_cast<std::uint64_t>(*seed);
              } else if (key == "init") {
                if (v.IsSequence()) {
                  if (v.size() != 3) return Error(v, where + ".init: expected [x, y, yaw]");
                  std::string text;
                  for (const auto& item : v) {
                    if (!item.IsScalar()) return Error(item, where + ".init: expected a number");
                    text += (text.empty() ? "" : ",") + item.Scalar();
                  }
                  spec.init = text;
                } else {
                  LS_ASSIGN_OR_RETURN(spec.init, Text(v, where + ".init"));
                }
                auto init = ParseInitialPose(spec.init == "gt" ? "global" : spec.init, Trajectory{}, where + ".init");
                if (!init.ok()) return Error(v, init.status().message());
              } else if (key == "params") {
                if (v.IsNull()) return Status::Ok();
                return ForEachKey(
                    v, where + ".params",
                    [&](const YAML::Node&, const std::string& section, const YAML::Node& sv) -> Status {
                      // Nested groups (amcl: {lidar_odom: {search: {...}}}) give dotted keys.
                      return ForEachYamlLeaf(
                          sv, file_, where + ".params." + section,
                          [&](const YAML::Node& pk, const std::string& pkey, const YAML::Node& pv) -> Status {
                            if (!pv.IsScalar()) return Error(pv, section + "." + pkey + ": expected a single value");
                            spec.params.push_back({section, pkey, pv.Scalar(), YamlLine(pk)});
                            return Status::Ok();
                          });
                    });
              } else {
                return Error(k, "unknown key '" + where + "." + key + "' (known: name, pipeline, seed, init, params)");
              }
              return Status::Ok();
            });
        !pipeline_status.ok()) {
      return pipeline_status;
    }
    if (spec.pipeline.empty()) return Error(node, where + ": missing 'pipeline'");
    if (spec.name.empty()) spec.name = spec.pipeline;
    return spec;
  }

  // The entries as written; names, pipelines and parameters are checked by
  // Project::Validate at each entry's line.
  Status Pipelines(const YAML::Node& node, Project& project) const {
    if (node.IsNull()) return Status::Ok();
    if (!node.IsSequence()) return Error(node, "pipelines: expected a list of {name, pipeline, params, seed, init}");
    if (node.size() > 1000) return Error(node, "pipelines: more than 1000 entries");
    for (std::size_t i = 0; i < node.size(); ++i) {
      LS_ASSIGN_OR_RETURN(PipelineSpec spec, Pipeline(node[i], i));
      spec.line = YamlLine(node[i]);
      project.pipelines.push_back(std::move(spec));
    }
    return Status::Ok();
  }

  Status StringList(const YAML::Node& node, const std::string& name, std::vector<std::string>* out) const {
    if (!node.IsSequence()) return Error(node, name + ": expected a list of section.key=value");
    if (node.size() > 10000) return Error(node, name + ": too many entries");
    for (const auto& item : node) {
      if (!item.IsScalar()) return Error(item, name + ": expected section.key=value");
      out->push_back(item.Scalar());
    }
    return Status::Ok();
  }

  Status Root(const YAML::Node& root, Project& project) const {
    if (!root.IsMap()) return Error(root, "expected a mapping of sections (name, input, map, pipelines, ...)");
    bool has_input = false;
    if (Status root_status = ForEachKey(
            root, "project",
            [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) -> Status {
              if (key == "schema_version") {
                const auto version = v.IsScalar() ? ParseInt(v.Scalar()) : std::nullopt;
                if (!version || *version != Project::kSchemaVersion) {
                  return Error(v, "schema_version: expected " + std::to_string(Project::kSchemaVersion));
                }
              } else if (key == "name") {
                project.lines.name = YamlLine(k);
                LS_ASSIGN_OR_RETURN(project.name, Text(v, "name"));
              } else if (key == "input") {
                has_input = true;
                project.lines.input = YamlLine(k);
                return Flat(v, "input", project.input,
                            [&](const std::string& ikey, const YAML::Node& iv, bool* handled) {
                              if (ikey != "set") return Status::Ok();
                              *handled = true;
                              return StringList(iv, "input.set", &project.input.set);
                            });
              } else if (key == "map") {
                project.lines.map = YamlLine(k);
                project.lines.map_file_sha256 = KeyLine(v, "file_sha256", project.lines.map);
                project.lines.map_mask_sha256 = KeyLine(v, "mask_sha256", project.lines.map);
                return Flat(v, "map", project.map);
              } else if (key == "mapping") {
                project.lines.mapping = YamlLine(k);
                return Flat(v, "mapping", project.mapping);
              } else if (key == "slam") {
                project.lines.slam = YamlLine(k);
                return Flat(v, "slam", project.slam);
              } else if (key == "keyframes") {
                project.lines.keyframes = YamlLine(k);
                return Flat(v, "keyframes", project.keyframes);
              } else if (key == "ground_truth_points") {
                project.lines.gt_points = YamlLine(k);
                project.lines.gt_file_sha256 = KeyLine(v, "file_sha256", project.lines.gt_points);
                return Flat(v, "ground_truth_points", project.gt_points);
              } else if (key == "evaluate") {
                project.lines.evaluate = YamlLine(k);
                return Flat(v, "evaluate", project.evaluation);
              } else if (key == "lost_track") {
                project.lines.lost_track = YamlLine(k);
                return Flat(v, "lost_track", project.lost_track);
              } else if (key == "report") {
                project.lines.report = YamlLine(k);
                return Flat(v, "report", project.report);
              } else if (key == "pipelines") {
                project.lines.pipelines = YamlLine(k);
                return Pipelines(v, project);
              } else {
                return Error(
                    k, "unknown key '" + key +
                           "' (known: schema_version, name, input, map, mapping, slam, keyframes, ground_truth_points, "
                           "evaluate, lost_track, report, pipelines)");
              }
              return Status::Ok();
            });
        !root_status.ok()) {
      return root_status;
    }
    if (!has_input) return Error(root, "missing 'input' (log: FILE or simulate: SCENARIO.yaml)");
    return Status::Ok();
  }

 private:
  std::string file_;
};

}  // namespace

Expected<Project> Project::Parse(std::string_view yaml_text, const std::string& file,
                                 const LocalizerRegistry& registry) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  Project project;
  project.base_dir = std::filesystem::path(file).parent_path().string();
  project.source_file = file;
  try {
    LS_RETURN_IF_ERROR(ProjectReader(file).Root(root, project));
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid project: " + e.msg);
  }
  LS_RETURN_IF_ERROR(project.Validate(registry, file));
  return project;
}

Expected<Project> Project::Load(const std::string& path, const LocalizerRegistry& registry) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path, kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(Project project, Parse(text, path, registry));
  LS_RETURN_IF_ERROR(project.VerifyParts(path));
  return project;
}

}  // namespace locstudio
