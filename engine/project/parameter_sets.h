#pragma once
// Named parameter sets of a project, persisted in `param_sets.yaml` beside
// project.yaml. The studio saves them from its Parameters dock; the batch
// tool applies one with `report --param-set NAME`. A set is complete: per
// pipeline of the project (by its name in project.yaml), the values that
// differ from the pipeline's defaults, and the seeds. Applying a set replaces
// each pipeline's parameters and seed; a pipeline the set does not list runs
// with its defaults.
//
//   schema_version: 1
//   sets:
//     - name: fewer particles
//       seed: 7                  # every pipeline's seed ...
//       seeds: {emcl2_fast: 3}   # ... unless named here
//       params:
//         amcl: {amcl.max_particles: 1500}
//
// Reading is strict: unknown keys, pipelines the project does not have, and
// values outside a field's range are errors naming file:line. Writing is
// atomic.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/pipeline/registry.h"
#include "engine/project/project.h"

namespace locstudio {

struct ParameterSet {
  std::string name;
  std::uint64_t seed = 1;                      // of every pipeline `seeds` does not name
  std::map<std::string, std::uint64_t> seeds;  // pipeline name -> seed
  // pipeline name -> "section.key=value" (non-default values, in field order)
  std::map<std::string, std::vector<std::string>> assignments;

  std::uint64_t SeedOf(const std::string& pipeline) const;
  bool operator==(const ParameterSet&) const = default;
};

inline constexpr char kParameterSetsFile[] = "param_sets.yaml";

// A missing file is no error (no sets yet): an empty list. `pipelines` are
// the project's: a set may name only those, and its values are checked
// against their field tables.
Expected<std::vector<ParameterSet>> ReadParameterSets(const std::string& path,
                                                      const std::vector<PipelineSpec>& pipelines,
                                                      const LocalizerRegistry& registry);
Expected<std::vector<ParameterSet>> ParseParameterSets(const std::string& yaml_text, const std::string& file,
                                                       const std::vector<PipelineSpec>& pipelines,
                                                       const LocalizerRegistry& registry);
std::string ParameterSetsToYaml(const std::vector<ParameterSet>& sets);
Status WriteParameterSets(const std::string& path, const std::vector<ParameterSet>& sets);

// The set named `name` in `sets`; an error listing the names there are.
Expected<ParameterSet> FindParameterSet(const std::vector<ParameterSet>& sets, const std::string& name,
                                        const std::string& file);

// Gives every pipeline the set's parameters (over its defaults) and seed.
// An error names a pipeline the set lists that `pipelines` does not have.
Status ApplyParameterSet(const ParameterSet& set, std::vector<PipelineSpec>* pipelines);

// Reads param_sets.yaml beside the project (Project::base_dir) and applies
// the set `name` to its pipelines; errors name the file (and the set names
// there are when `name` is not one of them).
Status ApplyParameterSetFromFile(const std::string& name, const LocalizerRegistry& registry, Project* project);

// "section.key=value" -> a setting: the section is the left side up to its
// first '.', the key the rest (dotted for a nested field:
// "amcl.lidar_odom.search.linear_window=0.3"). Error when there is no '='
// or no section.
Expected<ParamSetting> ParseAssignment(const std::string& assignment);

}  // namespace locstudio
