#include "engine/render/gl_functions.h"

#include <string>

namespace locstudio {

Expected<GlFunctions> GlFunctions::Load(const GlGetProcFn& get_proc) {
  if (!get_proc) return InvalidArgument("OpenGL loader: no GetProcAddress function given");
  GlFunctions f;
  // Casting between function pointer types is how every GL loader works:
  // the lookup returns a generic pointer to the real prototype.
#define LS_GL_LOAD(type, name)                                                           \
  {                                                                                      \
    GlProc p = get_proc("gl" #name);                                                     \
    if (p == nullptr) return Unsupported("OpenGL loader: gl" #name " is not available"); \
    f.name = reinterpret_cast<PFN##type##PROC>(p);                                       \
  }
  LS_GL_FUNCTIONS(LS_GL_LOAD)
#undef LS_GL_LOAD
  return f;
}

Status GlFunctions::CheckError(const char* what) const {
  GLenum first = GetError();
  if (first == GL_NO_ERROR) return Status::Ok();
  for (int i = 0; i < 16 && GetError() != GL_NO_ERROR; ++i) {
  }
  return Status(
      StatusCode::kInternal, std::string("OpenGL error 0x") + [&] {
        static const char* kHex = "0123456789abcdef";
        std::string s;
        for (int shift = 12; shift >= 0; shift -= 4) s += kHex[(first >> shift) & 0xf];
        return s;
      }() + " in " + what);
}

}  // namespace locstudio
