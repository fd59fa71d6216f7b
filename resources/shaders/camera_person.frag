#version 330 core
// Clothes, skin and hair by body part (engine/render/person_mesh.h), a
// light from above the camera, and a darker rim where the body is seen
// edge-on: the outline of a person against a wall.
in vec3 v_body;
in vec3 v_normal_c;
in vec3 v_pos_c;
in float v_z;
flat in int v_part;
flat in vec3 v_shirt_a;
flat in vec3 v_shirt_b;
flat in vec3 v_trousers;
flat in vec3 v_skin;
flat in vec4 v_hair;
layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_depth;

vec3 Shirt(vec3 b) {
  int pattern = int(v_hair.a + 0.5);
  if (pattern == 1) return mod(floor(b.z / 0.08), 2.0) < 0.5 ? v_shirt_a : v_shirt_b;
  if (pattern == 2) {
    float around = atan(b.y, b.x) * 0.13;  // metres around the body
    return mod(floor(around / 0.07) + floor(b.z / 0.07), 2.0) < 0.5 ? v_shirt_a : v_shirt_b;
  }
  if (pattern == 3 && b.x > 0.0 && abs(b.y) < 0.05 && v_part == 2) return v_shirt_b;  // open jacket
  return v_shirt_a;
}

void main() {
  vec3 b = v_body;
  vec3 c;
  if (v_part == 0) {
    c = b.z > 1.63 || (b.x < -0.01 && b.z > 1.52) ? v_hair.rgb : v_skin;
  } else if (v_part == 1) {
    c = v_skin;
  } else if (v_part == 2) {
    c = Shirt(b);
  } else if (v_part == 3 || v_part == 4) {
    c = b.z > 0.87 ? Shirt(b) : v_skin;
  } else {
    c = b.z < 0.11 ? vec3(0.09, 0.08, 0.08) : v_trousers * (0.9 + 0.1 * sign(b.x));
  }
  vec3 n = normalize(v_normal_c);
  vec3 to_eye = normalize(-v_pos_c);
  if (dot(n, to_eye) < 0.0) n = -n;
  float lit = 0.62 + 0.38 * max(dot(n, normalize(vec3(0.3, -0.6, -0.7))), 0.0);
  float rim = mix(0.3, 1.0, smoothstep(0.05, 0.5, dot(n, to_eye)));
  o_color = vec4(c * lit * rim, 1.0);
  o_depth = v_z;
}
