#include "engine/core/yaml_keys.h"

#include <yaml-cpp/yaml.h>

#include <set>

namespace locstudio {

long YamlLine(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

Status ForEachYamlKey(
    const YAML::Node& node, const std::string& file, const std::string& name,
    const std::function<Status(const YAML::Node& key_node, const std::string& key, const YAML::Node& value)>& fn) {
  const std::string prefix = name.empty() ? "" : name + ": ";
  if (!node.IsMap()) return ParseError(file, YamlLine(node), prefix + "expected a mapping of key: value");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) return ParseError(file, YamlLine(kv.first), prefix + "expected a key");
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      return ParseError(file, YamlLine(kv.first), "duplicate key '" + (name.empty() ? key : name + "." + key) + "'");
    }
    LS_RETURN_IF_ERROR(fn(kv.first, key, kv.second));
  }
  return Status::Ok();
}

}  // namespace locstudio
