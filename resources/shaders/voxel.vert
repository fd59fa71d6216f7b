#version 330 core
layout(location = 0) in vec3 a_pos;     // unit cube, -0.5 .. 0.5
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_center_size;
uniform mat4 u_mvp;
uniform vec2 u_zrange;
out vec3 v_color;
vec3 Ramp(float t) {  // blue -> cyan -> green -> yellow -> red
  t = clamp(t, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);
}
void main() {
  vec3 p = a_center_size.xyz + a_pos * a_center_size.w;
  gl_Position = u_mvp * vec4(p, 1.0);
  float t = (a_center_size.z - u_zrange.x) / max(u_zrange.y - u_zrange.x, 1e-6);
  vec3 light = normalize(vec3(0.4, 0.3, 0.85));
  float shade = 0.5 + 0.5 * max(dot(a_normal, light), 0.0);
  v_color = Ramp(t) * shade;
}
