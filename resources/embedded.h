#pragma once
// The files under resources/ that the engine uses, compiled into the
// program (resources/CMakeLists.txt embeds them at build time): the GLSL
// shaders of engine/render and the bundled DejaVu Sans font. No file is read
// at run time, so renders do not depend on what the machine has installed.

#include <string_view>
#include <vector>

namespace locstudio::resources {

// The bytes of resources/<path> ("shaders/text.vert", "fonts/DejaVuSans.ttf");
// empty when no such file is embedded. The bytes are followed by a NUL, so
// a text resource's data() is a C string.
std::string_view Find(std::string_view path);

// Every embedded path.
std::vector<std::string_view> List();

}  // namespace locstudio::resources
