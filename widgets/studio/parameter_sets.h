#pragma once
// Named parameter sets of a project, persisted in `param_sets.yaml` beside
// project.yaml (Qt-free). Each set holds, per pipeline (registry name), the
// values that differ from the pipeline's defaults, and the run seed:
//
//   schema_version: 1
//   sets:
//     - name: fewer particles
//       seed: 7
//       params:
//         amcl: {amcl.max_particles: 1500}
//
// Reading is strict: unknown keys, unknown pipelines, and values outside a
// field's range are errors naming file:line. Writing is atomic.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

struct ParameterSet {
  std::string name;
  std::uint64_t seed = 1;
  // pipeline -> "section.key=value" (non-default values, in field order)
  std::map<std::string, std::vector<std::string>> assignments;
  bool operator==(const ParameterSet&) const = default;
};

inline constexpr char kParameterSetsFile[] = "param_sets.yaml";

// A missing file is no error (no sets yet): an empty list.
Expected<std::vector<ParameterSet>> ReadParameterSets(const std::string& path);
Expected<std::vector<ParameterSet>> ParseParameterSets(const std::string& yaml_text, const std::string& file);
std::string ParameterSetsToYaml(const std::vector<ParameterSet>& sets);
Status WriteParameterSets(const std::string& path, const std::vector<ParameterSet>& sets);

}  // namespace locstudio
