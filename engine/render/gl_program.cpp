#include "engine/render/gl_program.h"

#include <cstdint>

namespace locstudio {
namespace {

Expected<GLuint> Compile(const GlFunctions& gl, GLenum type, const char* src, const char* name) {
  GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &src, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    gl.GetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    gl.DeleteShader(shader);
    return Status(StatusCode::kInternal, std::string("shader '") + name +
                                             (type == GL_VERTEX_SHADER ? "' (vertex)" : "' (fragment)") +
                                             " does not compile: " + log);
  }
  return shader;
}

const void* FloatOffset(int floats) {
  // GL takes buffer offsets as pointers.
  return reinterpret_cast<const void*>(static_cast<std::uintptr_t>(floats) * sizeof(float));
}

}  // namespace

Expected<GlProgram> GlProgram::Create(const GlFunctions& gl, const char* name, const char* vertex_src,
                                      const char* fragment_src) {
  LS_ASSIGN_OR_RETURN(GLuint vs, Compile(gl, GL_VERTEX_SHADER, vertex_src, name));
  auto fs = Compile(gl, GL_FRAGMENT_SHADER, fragment_src, name);
  if (!fs.ok()) {
    gl.DeleteShader(vs);
    return fs.status();
  }
  GlProgram program;
  program.id_ = gl.CreateProgram();
  gl.AttachShader(program.id_, vs);
  gl.AttachShader(program.id_, *fs);
  gl.LinkProgram(program.id_);
  gl.DeleteShader(vs);
  gl.DeleteShader(*fs);
  GLint ok = 0;
  gl.GetProgramiv(program.id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    gl.GetProgramInfoLog(program.id_, sizeof(log) - 1, nullptr, log);
    program.Destroy(gl);
    return Status(StatusCode::kInternal, std::string("shader program '") + name + "' does not link: " + log);
  }
  return program;
}

void GlProgram::Destroy(const GlFunctions& gl) {
  if (id_ != 0) gl.DeleteProgram(id_);
  id_ = 0;
}

void VertexStream::Init(const GlFunctions& gl, const std::vector<Attribute>& attributes, int vertex_stride_floats,
                        int instance_stride_floats) {
  gl.GenVertexArrays(1, &vao_);
  gl.GenBuffers(1, &vertex_vbo_);
  if (instance_stride_floats > 0) gl.GenBuffers(1, &instance_vbo_);
  gl.BindVertexArray(vao_);
  for (const Attribute& a : attributes) {
    const bool inst = a.per_instance && instance_vbo_ != 0;
    gl.BindBuffer(GL_ARRAY_BUFFER, inst ? instance_vbo_ : vertex_vbo_);
    const int stride = inst ? instance_stride_floats : vertex_stride_floats;
    gl.EnableVertexAttribArray(a.location);
    gl.VertexAttribPointer(a.location, a.components, GL_FLOAT, GL_FALSE,
                           static_cast<GLsizei>(stride * static_cast<int>(sizeof(float))),
                           FloatOffset(a.offset_floats));
    gl.VertexAttribDivisor(a.location, inst ? 1 : 0);
  }
  gl.BindVertexArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexStream::UploadVertices(const GlFunctions& gl, const void* data, std::size_t bytes, GLenum usage) {
  gl.BindBuffer(GL_ARRAY_BUFFER, vertex_vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, usage);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexStream::UploadInstances(const GlFunctions& gl, const void* data, std::size_t bytes) {
  gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_STREAM_DRAW);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexStream::Destroy(const GlFunctions& gl) {
  if (vertex_vbo_ != 0) gl.DeleteBuffers(1, &vertex_vbo_);
  if (instance_vbo_ != 0) gl.DeleteBuffers(1, &instance_vbo_);
  if (vao_ != 0) gl.DeleteVertexArrays(1, &vao_);
  vao_ = vertex_vbo_ = instance_vbo_ = 0;
}

}  // namespace locstudio
