#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec3 a_color;
layout(location = 3) in float a_material;
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_world;
out vec2 v_uv;
out vec3 v_color;
out float v_material;
out float v_z;
void main() {
  vec4 pc = u_view * vec4(a_pos, 1.0);
  v_z = pc.z;
  v_world = a_pos;
  v_uv = a_uv;
  v_color = a_color;
  v_material = a_material;
  gl_Position = u_proj * pc;
}
