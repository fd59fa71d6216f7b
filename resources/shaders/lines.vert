#version 330 core
layout(location = 0) in vec3 a_a;
layout(location = 1) in vec3 a_b;
layout(location = 2) in vec3 a_side_end_width;
layout(location = 3) in vec4 a_color;
uniform mat4 u_mvp;
uniform vec2 u_viewport;
out vec4 v_color;
void main() {
  vec4 ca = u_mvp * vec4(a_a, 1.0);
  vec4 cb = u_mvp * vec4(a_b, 1.0);
  vec2 half_vp = 0.5 * u_viewport;
  vec2 sa = ca.xy / ca.w * half_vp;
  vec2 sb = cb.xy / cb.w * half_vp;
  vec2 d = sb - sa;
  float len = length(d);
  vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-dir.y, dir.x);
  float hw = 0.5 * a_side_end_width.z;
  bool at_b = a_side_end_width.y > 0.5;
  vec4 c = at_b ? cb : ca;
  vec2 off = n * a_side_end_width.x * hw + dir * (at_b ? hw : -hw);
  c.xy += off / half_vp * c.w;
  gl_Position = c;
  v_color = a_color;
}
