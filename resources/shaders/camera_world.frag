#version 330 core
in vec3 v_world;
in vec2 v_uv;
in vec3 v_color;
in float v_material;
in float v_z;
uniform sampler2D u_atlas;
layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth;
void main() {
  vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
  float lit = 0.8 + 0.2 * abs(dot(n, vec3(0.5, 0.8, 0.33)));
  vec3 c;
  if (v_material < 0.5) {
    c = texture(u_atlas, v_uv).rgb;
  } else {
    c = v_color * (1.0 + 0.01 * sin(0.31 * v_world.x + 0.23 * v_world.y + 0.6 * v_world.z));
  }
  o_color = vec4(c * lit, 1.0);
  o_depth = v_z;
}
