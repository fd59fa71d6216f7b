#pragma once
// The one GL type our public headers need: a function that looks up a GL
// entry point by name. OSMesa passes OSMesaGetProcAddress, a QOpenGLWidget
// passes its context's getProcAddress. No GL header is included here.

#include <functional>

namespace locstudio {

using GlProc = void (*)();
using GlGetProcFn = std::function<GlProc(const char* name)>;

}  // namespace locstudio
