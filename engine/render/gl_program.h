#pragma once
// INTERNAL to engine/render: small owners of GL objects (programs, vertex
// streams, textures). Each must be destroyed with its context current.

#include <string>
#include <vector>

#include "engine/render/gl_functions.h"

namespace locstudio {

class GlProgram {
 public:
  GlProgram() = default;
  // Compiles "#version 330 core" shaders; the error carries the GL log.
  static Expected<GlProgram> Create(const GlFunctions& gl, const char* name, const char* vertex_src,
                                    const char* fragment_src);
  void Destroy(const GlFunctions& gl);
  GLuint id() const { return id_; }
  GLint Uniform(const GlFunctions& gl, const char* name) const { return gl.GetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

// One VAO with one or two float VBOs (per-vertex, and optionally
// per-instance), re-filled with glBufferData on each Upload.
class VertexStream {
 public:
  struct Attribute {
    GLuint location;
    GLint components;
    int offset_floats;
    bool per_instance = false;
  };
  void Init(const GlFunctions& gl, const std::vector<Attribute>& attributes, int vertex_stride_floats,
            int instance_stride_floats = 0);
  void UploadVertices(const GlFunctions& gl, const void* data, std::size_t bytes, GLenum usage = GL_STREAM_DRAW);
  void UploadInstances(const GlFunctions& gl, const void* data, std::size_t bytes);
  void Bind(const GlFunctions& gl) const { gl.BindVertexArray(vao_); }
  void Destroy(const GlFunctions& gl);

 private:
  GLuint vao_ = 0;
  GLuint vertex_vbo_ = 0;
  GLuint instance_vbo_ = 0;
};

}  // namespace locstudio
