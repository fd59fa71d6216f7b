#pragma once
// INTERNAL to engine/render: the GLSL sources, resources/shaders/<file>
// compiled into the program (resources/embedded.h).

#include <string>
#include <string_view>

#include "engine/core/check.h"
#include "resources/embedded.h"

namespace locstudio {

// The source of resources/shaders/<file> as a C string; a missing file is
// a build error (the list in resources/CMakeLists.txt), so it is checked.
inline const char* Shader(std::string_view file) {
  const std::string_view src = resources::Find("shaders/" + std::string(file));
  LS_CHECK(!src.empty()) << "shader resources/shaders/" << file << " is not embedded";
  return src.data();
}

}  // namespace locstudio
