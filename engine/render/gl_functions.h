#pragma once
// INTERNAL to engine/render (included by its .cpp files only): the table of
// OpenGL 3.3 core entry points the renderer uses, filled by a GlGetProcFn.
// Prototypes and enums come from the Khronos <GL/glcorearb.h>.

#include <GL/glcorearb.h>

#include "engine/core/status.h"
#include "engine/render/gl_proc.h"

namespace locstudio {

// X(type-suffix, name): PFN<NAME>PROC gl<name>.
#define LS_GL_FUNCTIONS(X)                                            \
  X(GLGETERROR, GetError)                                             \
  X(GLGETINTEGERV, GetIntegerv)                                       \
  X(GLGETSTRING, GetString)                                           \
  X(GLVIEWPORT, Viewport)                                             \
  X(GLCLEARCOLOR, ClearColor)                                         \
  X(GLCLEAR, Clear)                                                   \
  X(GLENABLE, Enable)                                                 \
  X(GLDISABLE, Disable)                                               \
  X(GLBLENDFUNCSEPARATE, BlendFuncSeparate)                           \
  X(GLDEPTHFUNC, DepthFunc)                                           \
  X(GLDEPTHMASK, DepthMask)                                           \
  X(GLFINISH, Finish)                                                 \
  X(GLPIXELSTOREI, PixelStorei)                                       \
  X(GLREADPIXELS, ReadPixels)                                         \
  X(GLGENTEXTURES, GenTextures)                                       \
  X(GLDELETETEXTURES, DeleteTextures)                                 \
  X(GLBINDTEXTURE, BindTexture)                                       \
  X(GLTEXIMAGE2D, TexImage2D)                                         \
  X(GLTEXSUBIMAGE2D, TexSubImage2D)                                   \
  X(GLTEXPARAMETERI, TexParameteri)                                   \
  X(GLACTIVETEXTURE, ActiveTexture)                                   \
  X(GLGENBUFFERS, GenBuffers)                                         \
  X(GLDELETEBUFFERS, DeleteBuffers)                                   \
  X(GLBINDBUFFER, BindBuffer)                                         \
  X(GLBUFFERDATA, BufferData)                                         \
  X(GLGENVERTEXARRAYS, GenVertexArrays)                               \
  X(GLDELETEVERTEXARRAYS, DeleteVertexArrays)                         \
  X(GLBINDVERTEXARRAY, BindVertexArray)                               \
  X(GLENABLEVERTEXATTRIBARRAY, EnableVertexAttribArray)               \
  X(GLVERTEXATTRIBPOINTER, VertexAttribPointer)                       \
  X(GLVERTEXATTRIBDIVISOR, VertexAttribDivisor)                       \
  X(GLDRAWARRAYS, DrawArrays)                                         \
  X(GLDRAWARRAYSINSTANCED, DrawArraysInstanced)                       \
  X(GLCREATESHADER, CreateShader)                                     \
  X(GLSHADERSOURCE, ShaderSource)                                     \
  X(GLCOMPILESHADER, CompileShader)                                   \
  X(GLGETSHADERIV, GetShaderiv)                                       \
  X(GLGETSHADERINFOLOG, GetShaderInfoLog)                             \
  X(GLDELETESHADER, DeleteShader)                                     \
  X(GLCREATEPROGRAM, CreateProgram)                                   \
  X(GLATTACHSHADER, AttachShader)                                     \
  X(GLBINDATTRIBLOCATION, BindAttribLocation)                         \
  X(GLLINKPROGRAM, LinkProgram)                                       \
  X(GLGETPROGRAMIV, GetProgramiv)                                     \
  X(GLGETPROGRAMINFOLOG, GetProgramInfoLog)                           \
  X(GLDELETEPROGRAM, DeleteProgram)                                   \
  X(GLUSEPROGRAM, UseProgram)                                         \
  X(GLGETUNIFORMLOCATION, GetUniformLocation)                         \
  X(GLUNIFORM1I, Uniform1i)                                           \
  X(GLUNIFORM1F, Uniform1f)                                           \
  X(GLUNIFORM2I, Uniform2i)                                           \
  X(GLUNIFORM2F, Uniform2f)                                           \
  X(GLUNIFORM3F, Uniform3f)                                           \
  X(GLUNIFORM4F, Uniform4f)                                           \
  X(GLUNIFORMMATRIX4FV, UniformMatrix4fv)                             \
  X(GLGENFRAMEBUFFERS, GenFramebuffers)                               \
  X(GLDELETEFRAMEBUFFERS, DeleteFramebuffers)                         \
  X(GLBINDFRAMEBUFFER, BindFramebuffer)                               \
  X(GLFRAMEBUFFERRENDERBUFFER, FramebufferRenderbuffer)               \
  X(GLCHECKFRAMEBUFFERSTATUS, CheckFramebufferStatus)                 \
  X(GLGENRENDERBUFFERS, GenRenderbuffers)                             \
  X(GLDELETERENDERBUFFERS, DeleteRenderbuffers)                       \
  X(GLBINDRENDERBUFFER, BindRenderbuffer)                             \
  X(GLRENDERBUFFERSTORAGEMULTISAMPLE, RenderbufferStorageMultisample) \
  X(GLBLITFRAMEBUFFER, BlitFramebuffer)

struct GlFunctions {
#define LS_GL_DECLARE(type, name) PFN##type##PROC name = nullptr;
  LS_GL_FUNCTIONS(LS_GL_DECLARE)
#undef LS_GL_DECLARE

  // Fills every entry; an error names the first missing function. Needs a
  // current context for some loaders (WGL), so call it with one current.
  static Expected<GlFunctions> Load(const GlGetProcFn& get_proc);

  // An error with `what` and the GL error code when glGetError reports one
  // (drains the error queue).
  Status CheckError(const char* what) const;
};

}  // namespace locstudio
