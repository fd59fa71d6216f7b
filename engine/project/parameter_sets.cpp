// param_sets.yaml: read strictly, written with yaml-cpp's emitter, applied
// to a project's pipelines.

#include "engine/project/parameter_sets.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "engine/core/config_io.h"
#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/yaml_emit.h"
#include "engine/core/yaml_keys.h"
#include "engine/project/pipeline_run.h"

namespace locstudio {

namespace {

class SetsReader {
 public:
  SetsReader(const std::string& file, const std::vector<PipelineSpec>& pipelines, const LocalizerRegistry& registry)
      : file_(file), pipelines_(pipelines), registry_(registry) {}

  Expected<std::vector<ParameterSet>> Root(const YAML::Node& root) const {
    std::vector<ParameterSet> sets;
    if (root.IsNull()) return sets;
    LS_RETURN_IF_ERROR(ForEachYamlKey(root, file_, "param_sets",
                                      [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
                                        if (key == "schema_version") {
                                          const auto version = v.IsScalar() ? ParseInt(v.Scalar()) : std::nullopt;
                                          if (!version || *version != 1) return Error(v, "schema_version: expected 1");
                                          return Status::Ok();
                                        }
                                        if (key == "sets") return Sets(v, &sets);
                                        return Error(k, "unknown key '" + key + "' (known: schema_version, sets)");
                                      }));
    return sets;
  }

 private:
  Status Error(const YAML::Node& node, const std::string& what) const {
    return ParseError(file_, YamlLine(node), what);
  }

  const PipelineSpec* FindPipeline(const std::string& name) const {
    for (const auto& p : pipelines_) {
      if (p.name == name) return &p;
    }
    return nullptr;
  }

  Status UnknownPipeline(const YAML::Node& node, const std::string& where, const std::string& name) const {
    std::string known;
    for (const auto& p : pipelines_) known += (known.empty() ? "" : ", ") + p.name;
    return Error(node, where + ": the project has no pipeline '" + name + "' (it has: " + known + ")");
  }

  Status Sets(const YAML::Node& v, std::vector<ParameterSet>* sets) const {
    if (v.IsNull()) return Status::Ok();
    if (!v.IsSequence()) return Error(v, "sets: expected a list of {name, seed, seeds, params}");
    if (v.size() > 10000) return Error(v, "sets: more than 10000 entries");
    std::set<std::string> names;
    for (std::size_t i = 0; i < v.size(); ++i) {
      LS_ASSIGN_OR_RETURN(ParameterSet set, Set(v[i], i));
      if (!names.insert(set.name).second) return Error(v[i], "sets: duplicate name '" + set.name + "'");
      sets->push_back(std::move(set));
    }
    return Status::Ok();
  }

  Expected<std::uint64_t> Seed(const YAML::Node& v, const std::string& where) const {
    const auto seed = v.IsScalar() ? ParseInt(v.Scalar()) : std::nullopt;
    if (!seed || *seed < 0) return Error(v, where + ": expected a non-negative integer");
    return static_cast<std::uint64_t>(*seed);
  }

  Expected<ParameterSet> Set(const YAML::Node& node, std::size_t index) const {
    ParameterSet set;
    const std::string where = "sets[" + std::to_string(index) + "]";
    bool has_name = false;
    LS_RETURN_IF_ERROR(ForEachYamlKey(
        node, file_, where, [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) -> Status {
          if (key == "name") {
            if (!v.IsScalar() || v.Scalar().empty()) return Error(v, where + ".name: expected a non-empty name");
            set.name = v.Scalar();
            has_name = true;
          } else if (key == "seed") {
            LS_ASSIGN_OR_RETURN(set.seed, Seed(v, where + ".seed"));
          } else if (key == "seeds") {
            return Seeds(v, where + ".seeds", &set);
          } else if (key == "params") {
            return Params(v, where + ".params", &set);
          } else {
            return Error(k, "unknown key '" + where + "." + key + "' (known: name, seed, seeds, params)");
          }
          return Status::Ok();
        }));
    if (!has_name) return Error(node, where + ": missing 'name'");
    return set;
  }

  Status Seeds(const YAML::Node& node, const std::string& where, ParameterSet* set) const {
    if (node.IsNull()) return Status::Ok();
    return ForEachYamlKey(node, file_, where, [&](const YAML::Node& k, const std::string& name, const YAML::Node& v) {
      if (FindPipeline(name) == nullptr) return UnknownPipeline(k, where, name);
      LS_ASSIGN_OR_RETURN(set->seeds[name], Seed(v, where + "." + name));
      return Status::Ok();
    });
  }

  Status Params(const YAML::Node& node, const std::string& where, ParameterSet* set) const {
    if (node.IsNull()) return Status::Ok();
    return ForEachYamlKey(node, file_, where, [&](const YAML::Node& pk, const std::string& name, const YAML::Node& pv) {
      const PipelineSpec* spec = FindPipeline(name);
      if (spec == nullptr) return UnknownPipeline(pk, where, name);
      auto factory = registry_.MakeFactory(spec->pipeline);
      if (!factory.ok()) return Error(pk, where + "." + name + ": " + factory.status().message());
      std::vector<ConfigView> views = (*factory)->Parameters();
      auto& list = set->assignments[name];
      if (pv.IsNull()) return Status::Ok();
      // Keys are section.key (amcl.lidar_odom.search.linear_window), or nested mappings of them.
      return ForEachYamlLeaf(pv, file_, where + "." + name,
                             [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
                               if (!v.IsScalar()) return Error(v, name + "." + key + ": expected a single value");
                               if (key.find('.') == std::string::npos)
                                 return Error(k, name + "." + key + ": expected section.key");
                               const std::string assignment = key + "=" + v.Scalar();
                               if (Status s = ApplyOverride(assignment, views); !s.ok())
                                 return Error(k, name + ": " + s.message());
                               list.push_back(assignment);
                               return Status::Ok();
                             });
    });
  }

  std::string file_;
  const std::vector<PipelineSpec>& pipelines_;
  const LocalizerRegistry& registry_;
};

}  // namespace

std::uint64_t ParameterSet::SeedOf(const std::string& pipeline) const {
  const auto it = seeds.find(pipeline);
  return it == seeds.end() ? seed : it->second;
}

Expected<std::vector<ParameterSet>> ParseParameterSets(const std::string& yaml_text, const std::string& file,
                                                       const std::vector<PipelineSpec>& pipelines,
                                                       const LocalizerRegistry& registry) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    return SetsReader(file, pipelines, registry).Root(root);
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
}

Expected<std::vector<ParameterSet>> ReadParameterSets(const std::string& path,
                                                      const std::vector<PipelineSpec>& pipelines,
                                                      const LocalizerRegistry& registry) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::vector<ParameterSet>{};
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path, kMaxConfigFileBytes));
  return ParseParameterSets(text, path, pipelines, registry);
}

std::string ParameterSetsToYaml(const std::vector<ParameterSet>& sets) {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << YAML::Comment(
             "locstudio parameter sets (the studio's Parameters dock): per pipeline of the project, the\n"
             "values that differ from its defaults, and the seeds. locstudio-batch report --param-set NAME\n"
             "runs the project with one of them.")
      << YAML::Newline;
  out << YAML::BeginMap << YAML::Key << "schema_version" << YAML::Value << 1;
  out << YAML::Key << "sets" << YAML::Value;
  if (sets.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const ParameterSet& s : sets) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
    out << YAML::Key << "seed" << YAML::Value << std::to_string(s.seed);
    if (!s.seeds.empty()) {
      out << YAML::Key << "seeds" << YAML::Value << YAML::BeginMap;
      for (const auto& [pipeline, seed] : s.seeds) out << YAML::Key << pipeline << YAML::Value << std::to_string(seed);
      out << YAML::EndMap;
    }
    out << YAML::Key << "params" << YAML::Value;
    if (s.assignments.empty()) out << YAML::Flow;
    out << YAML::BeginMap;
    for (const auto& [pipeline, list] : s.assignments) {
      out << YAML::Key << pipeline << YAML::Value;
      if (list.empty()) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const std::string& a : list) {
        const auto eq = a.find('=');
        if (eq != std::string::npos) out << YAML::Key << a.substr(0, eq) << YAML::Value << a.substr(eq + 1);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return YamlText(out);
}

Status WriteParameterSets(const std::string& path, const std::vector<ParameterSet>& sets) {
  return WriteFileAtomic(path, ParameterSetsToYaml(sets));
}

Expected<ParameterSet> FindParameterSet(const std::vector<ParameterSet>& sets, const std::string& name,
                                        const std::string& file) {
  std::string known;
  for (const auto& s : sets) {
    if (s.name == name) return s;
    known += (known.empty() ? "'" : ", '") + s.name + "'";
  }
  return NotFound(file + ": no parameter set '" + name + "' (" +
                  (known.empty() ? "the file has none" : "it has " + known) + ")");
}

Expected<ParamSetting> ParseAssignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot > eq || dot + 1 == eq) {
    return InvalidArgument("'" + assignment + "': expected section.key=value");
  }
  return ParamSetting{assignment.substr(0, dot), assignment.substr(dot + 1, eq - dot - 1), assignment.substr(eq + 1),
                      0};
}

Status ApplyParameterSet(const ParameterSet& set, std::vector<PipelineSpec>* pipelines) {
  for (const auto& entry : set.assignments) {
    const std::string& name = entry.first;
    const bool known = std::any_of(pipelines->begin(), pipelines->end(), [&](const auto& p) { return p.name == name; });
    if (!known)
      return InvalidArgument("parameter set '" + set.name + "' names pipeline '" + name +
                             "', which the project does not have");
  }
  for (PipelineSpec& spec : *pipelines) {
    spec.params.clear();
    spec.seed = set.SeedOf(spec.name);
    const auto it = set.assignments.find(spec.name);
    if (it == set.assignments.end()) continue;
    for (const std::string& a : it->second) {
      LS_ASSIGN_OR_RETURN(ParamSetting setting, ParseAssignment(a));
      spec.params.push_back(std::move(setting));
    }
  }
  return Status::Ok();
}

Status ApplyParameterSetFromFile(const std::string& name, const LocalizerRegistry& registry, Project* project) {
  const std::string path = project->Resolve(kParameterSetsFile);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return NotFound(path + ": no such file, so no parameter set '" + name + "' (the studio saves its sets there)");
  }
  LS_ASSIGN_OR_RETURN(const auto sets, ReadParameterSets(path, project->pipelines, registry));
  LS_ASSIGN_OR_RETURN(const ParameterSet set, FindParameterSet(sets, name, path));
  return ApplyParameterSet(set, &project->pipelines);
}

}  // namespace locstudio
