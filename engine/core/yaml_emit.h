#pragma once
// The one way our YAML files are written (project.yaml, param_sets.yaml,
// dataset.yaml): documents are built with yaml-cpp's YAML::Emitter, which
// quotes a scalar whenever plain YAML would read it back as something else
// ("Null", "~", "#x", "a: b", leading or trailing spaces, newlines, the
// empty string) and escapes what a plain or quoted scalar cannot hold.
// Only YAML::Emitter is declared here, so yaml-cpp stays out of our headers;
// the .cpp files that write include yaml-cpp themselves.

#include <string>
#include <string_view>

namespace YAML {
class Emitter;
}  // namespace YAML

namespace locstudio {

// Sets up an emitter as our files are written: block style, two-space
// indents, UTF-8 kept as it is.
void ConfigureYamlEmitter(YAML::Emitter& out);

// The emitted document, ending in a newline. An emitter in an error state
// (unbalanced Begin/End) is a programming error.
std::string YamlText(const YAML::Emitter& out);

// `value` as one YAML scalar (plain when that reads back as the same
// string, else double-quoted), for a value written on its own line.
std::string YamlScalar(std::string_view value);

}  // namespace locstudio
