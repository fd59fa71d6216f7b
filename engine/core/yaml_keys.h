#pragma once
// Strict walks over YAML mappings for our readers (project.yaml,
// scenario.yaml, param_sets.yaml, config files): every error names the file and line.
// Only YAML::Node is declared here, so yaml-cpp stays out of our headers;
// the .cpp files that call these include yaml-cpp themselves.

#include <functional>
#include <string>

#include "engine/core/status.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace locstudio {

// 1-based line of a node in its file; 0 when the node has none.
long YamlLine(const YAML::Node& node);

// Calls fn(key_node, key, value) for each entry of the mapping `node`, in
// order, and stops at the first error it returns. A non-mapping, a
// non-scalar key or a duplicate key is an error at FILE:LINE naming `name`
// (duplicates as 'name.key'; an empty `name` for the top level of a file
// whose keys need no prefix gives plain 'key').
Status ForEachYamlKey(
    const YAML::Node& node, const std::string& file, const std::string& name,
    const std::function<Status(const YAML::Node& key_node, const std::string& key, const YAML::Node& value)>& fn);

// As ForEachYamlKey, but a mapping under a key holds that key's nested
// entries (a config's nested groups): fn(key_node, dotted_key, value) is
// called for each entry that is not a mapping, with the keys on the way
// joined by '.' ("lidar_odom.search.linear_window"). A key may also be
// written dotted; an entry reached twice, in either spelling, is a
// duplicate-key error at FILE:LINE.
Status ForEachYamlLeaf(
    const YAML::Node& node, const std::string& file, const std::string& name,
    const std::function<Status(const YAML::Node& key_node, const std::string& key, const YAML::Node& value)>& fn);

}  // namespace locstudio
