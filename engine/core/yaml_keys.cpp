#include "engine/core/yaml_keys.h"

#include <yaml-cpp/yaml.h>

#include <set>

namespace locstudio {

long YamlLine(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

Status ForEachYamlKey(
    const YAML::Node& node, const std::string& file, const std::string& name,
    const std::function<Status(const YAML::Node& key_node, const std::string& key, const YAML::Node& value)>& fn) {
  const std::string where = name.empty() ? "the top level" : name;
  if (!node.IsMap()) return ParseError(file, YamlLine(node), where + ": expected a mapping of key: value");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) return ParseError(file, YamlLine(kv.first), where + ": expected a key");
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      return ParseError(file, YamlLine(kv.first), "duplicate key '" + (name.empty() ? key : name + "." + key) + "'");
    }
    LS_RETURN_IF_ERROR(fn(kv.first, key, kv.second));
  }
  return Status::Ok();
}

namespace {

Status WalkLeaves(
    const YAML::Node& node, const std::string& file, const std::string& name, const std::string& prefix,
    std::set<std::string>* seen,
    const std::function<Status(const YAML::Node& key_node, const std::string& key, const YAML::Node& value)>& fn) {
  return ForEachYamlKey(node, file, prefix.empty() ? name : name + "." + prefix.substr(0, prefix.size() - 1),
                        [&](const YAML::Node& key_node, const std::string& key, const YAML::Node& value) -> Status {
                          const std::string full = prefix + key;
                          if (value.IsMap()) return WalkLeaves(value, file, name, full + ".", seen, fn);
                          if (!seen->insert(full).second) {
                            return ParseError(file, YamlLine(key_node), "duplicate key '" + name + "." + full + "'");
                          }
                          return fn(key_node, full, value);
                        });
}

}  // namespace

Status ForEachYamlLeaf(
    const YAML::Node& node, const std::string& file, const std::string& name,
    const std::function<Status(const YAML::Node& key_node, const std::string& key, const YAML::Node& value)>& fn) {
  std::set<std::string> seen;
  return WalkLeaves(node, file, name, "", &seen, fn);
}

}  // namespace locstudio
