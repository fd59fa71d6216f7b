#include "engine/core/yaml_emit.h"

#include <yaml-cpp/yaml.h>

#include "engine/core/check.h"

namespace locstudio {

void ConfigureYamlEmitter(YAML::Emitter& out) {
  out.SetIndent(2);
  out.SetOutputCharset(YAML::EmitNonAscii);
  out.SetStringFormat(YAML::Auto);
}

std::string YamlText(const YAML::Emitter& out) {
  LS_CHECK(out.good()) << "YAML emitter: " << out.GetLastError();
  std::string text(out.c_str(), out.size());
  if (text.empty() || text.back() != '\n') text += '\n';
  return text;
}

std::string YamlScalar(std::string_view value) {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << std::string(value);
  LS_CHECK(out.good()) << "YAML emitter: " << out.GetLastError();
  return std::string(out.c_str(), out.size());
}

}  // namespace locstudio
