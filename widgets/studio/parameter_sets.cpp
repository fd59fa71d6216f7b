#include "widgets/studio/parameter_sets.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "engine/core/config_io.h"
#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/yaml_emit.h"
#include "engine/core/yaml_keys.h"
#include "engine/pipeline/default_registry.h"

namespace locstudio {

namespace {

class SetsReader {
 public:
  explicit SetsReader(const std::string& file) : file_(file), registry_(MakeDefaultRegistry()) {}

  Status Error(const YAML::Node& node, const std::string& what) const { return ParseError(file_, YamlLine(node), what); }

  // fn(key_node, key, value) per entry (ForEachYamlKey).
  template <typename Fn>
  Status ForEachKey(const YAML::Node& node, const std::string& name, Fn&& fn) const {
    return ForEachYamlKey(node, file_, name, fn);
  }

  Status Params(const YAML::Node& node, const std::string& where, ParameterSet* set) const {
    if (node.IsNull()) return Status::Ok();
    return ForEachKey(node, where, [&](const YAML::Node& pk, const std::string& pipeline, const YAML::Node& pv) {
      auto factory = registry_.MakeFactory(pipeline);
      if (!factory.ok()) return Error(pk, where + ": " + factory.status().message());
      std::vector<ConfigView> views = (*factory)->Parameters();
      auto& list = set->assignments[pipeline];
      if (pv.IsNull()) return Status::Ok();
      return ForEachKey(pv, where + "." + pipeline, [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
        if (!v.IsScalar()) return Error(v, pipeline + "." + key + ": expected a single value");
        if (key.find('.') == std::string::npos) return Error(k, pipeline + "." + key + ": expected section.key");
        const std::string assignment = key + "=" + v.Scalar();
        if (Status s = ApplyOverride(assignment, views); !s.ok()) return Error(k, pipeline + ": " + s.message());
        list.push_back(assignment);
        return Status::Ok();
      });
    });
  }

  Expected<ParameterSet> Set(const YAML::Node& node, std::size_t index) const {
    ParameterSet set;
    const std::string where = "sets[" + std::to_string(index) + "]";
    bool has_name = false;
    LS_RETURN_IF_ERROR(ForEachKey(node, where, [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
      if (key == "name") {
        if (!v.IsScalar() || v.Scalar().empty()) return Error(v, where + ".name: expected a non-empty name");
        set.name = v.Scalar();
        has_name = true;
      } else if (key == "seed") {
        const auto seed = v.IsScalar() ? ParseInt(v.Scalar()) : std::nullopt;
        if (!seed || *seed < 0) return Error(v, where + ".seed: expected a non-negative integer");
        set.seed = static_cast<std::uint64_t>(*seed);
      } else if (key == "params") {
        return Params(v, where + ".params", &set);
      } else {
        return Error(k, "unknown key '" + where + "." + key + "' (known: name, seed, params)");
      }
      return Status::Ok();
    }));
    if (!has_name) return Error(node, where + ": missing 'name'");
    return set;
  }

  Expected<std::vector<ParameterSet>> Root(const YAML::Node& root) const {
    std::vector<ParameterSet> sets;
    if (root.IsNull()) return sets;
    LS_RETURN_IF_ERROR(ForEachKey(root, "param_sets", [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
      if (key == "schema_version") {
        const auto version = v.IsScalar() ? ParseInt(v.Scalar()) : std::nullopt;
        if (!version || *version != 1) return Error(v, "schema_version: expected 1");
      } else if (key == "sets") {
        if (v.IsNull()) return Status::Ok();
        if (!v.IsSequence()) return Error(v, "sets: expected a list of {name, seed, params}");
        if (v.size() > 10000) return Error(v, "sets: more than 10000 entries");
        std::set<std::string> names;
        for (std::size_t i = 0; i < v.size(); ++i) {
          LS_ASSIGN_OR_RETURN(ParameterSet set, Set(v[i], i));
          if (!names.insert(set.name).second) return Error(v[i], "sets: duplicate name '" + set.name + "'");
          sets.push_back(std::move(set));
        }
      } else {
        return Error(k, "unknown key '" + key + "' (known: schema_version, sets)");
      }
      return Status::Ok();
    }));
    return sets;
  }

 private:
  std::string file_;
  LocalizerRegistry registry_;
};

}  // namespace

Expected<std::vector<ParameterSet>> ParseParameterSets(const std::string& yaml_text, const std::string& file) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    return SetsReader(file).Root(root);
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
}

Expected<std::vector<ParameterSet>> ReadParameterSets(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::vector<ParameterSet>{};
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseParameterSets(text, path);
}

std::string ParameterSetsToYaml(const std::vector<ParameterSet>& sets) {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << YAML::Comment(
             "locstudio parameter sets (the studio's Parameters dock): per pipeline, the values\n"
             "that differ from its defaults, and the run seed.")
      << YAML::Newline;
  out << YAML::BeginMap << YAML::Key << "schema_version" << YAML::Value << 1;
  out << YAML::Key << "sets" << YAML::Value;
  if (sets.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const ParameterSet& s : sets) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
    out << YAML::Key << "seed" << YAML::Value << std::to_string(s.seed);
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

}  // namespace locstudio
