#pragma once
// Reading and writing config structs (through their ConfigViews) as YAML,
// and `section.key=value` overrides. Strict: an unknown section or key is an
// error that names it, the file and the line.
//
// File layout: one mapping per section.
//
//   amcl:
//     max_particles: 5000
//   evaluate:
//     align: se3

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"

namespace locstudio {

// Applies every section of the YAML text to the matching view.
// `source` names the file in messages. A section missing from the text keeps
// its values. With `allow_unknown_sections`, sections no view claims are
// skipped (for files that carry other things too, e.g. a project file).
Status LoadConfigYamlText(std::string_view yaml_text, const std::string& source, std::vector<ConfigView>& views,
                          bool allow_unknown_sections = false);
Status LoadConfigYamlFile(const std::string& path, std::vector<ConfigView>& views, bool allow_unknown_sections = false);

// Applies "section.key=value" (the section may be omitted when only one view
// has that key).
Status ApplyOverride(std::string_view assignment, std::vector<ConfigView>& views);

// YAML for the views; with comments, each key carries its unit, range and
// description (the generated defaults.yaml).
std::string ConfigToYaml(const std::vector<ConfigView>& views, bool with_comments);
// Writes atomically.
Status SaveConfigYamlFile(const std::string& path, const std::vector<ConfigView>& views, bool with_comments);

}  // namespace locstudio
