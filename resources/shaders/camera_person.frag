#version 330 core
in vec3 v_world;
in vec2 v_surface;
in float v_z;
flat in vec3 v_a;
flat in vec3 v_b;
flat in vec4 v_legs;
flat in float v_height;
layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth;
void main() {
  float z = v_surface.y;
  vec3 c;
  if (z > v_height - 0.05) {
    c = vec3(0.15, 0.1, 0.08);                       // hair
  } else if (z > v_height - 0.27) {
    c = vec3(0.86, 0.66, 0.52);                      // face
  } else if (z > 0.85) {
    vec2 k = floor(v_surface / v_legs.w);            // patterned shirt
    c = mod(k.x + k.y, 2.0) < 0.5 ? v_a : v_b;
  } else {
    c = mod(floor(v_surface.x / 0.05), 2.0) < 0.5 ? v_legs.rgb : 0.7 * v_legs.rgb;
  }
  vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
  float lit = 0.75 + 0.25 * abs(dot(n, vec3(0.5, 0.8, 0.33)));
  o_color = vec4(c * lit, 1.0);
  o_depth = v_z;
}
