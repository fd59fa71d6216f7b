#version 330 core
layout(location = 0) in vec4 a_unit;
layout(location = 1) in vec4 a_body;   // x, y, radius, height
layout(location = 2) in vec3 a_shirt_a;
layout(location = 3) in vec3 a_shirt_b;
layout(location = 4) in vec4 a_legs;   // trousers rgb, checker cell
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_world;
out vec2 v_surface;
out float v_z;
flat out vec3 v_a;
flat out vec3 v_b;
flat out vec4 v_legs;
flat out float v_height;
void main() {
  vec3 p = vec3(a_body.x + a_body.z * a_unit.x, a_body.y + a_body.z * a_unit.y, a_unit.z * a_body.w);
  vec4 pc = u_view * vec4(p, 1.0);
  v_z = pc.z;
  v_world = p;
  v_surface = vec2(a_unit.w * a_body.z, p.z);
  v_a = a_shirt_a;
  v_b = a_shirt_b;
  v_legs = a_legs;
  v_height = a_body.w;
  gl_Position = u_proj * pc;
}
