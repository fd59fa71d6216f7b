#version 330 core
// A person of the simulated camera (engine/render/person_mesh.h): the
// reference body swung at the hips and shoulders by the walking phase,
// scaled to the person's size, turned to the heading, put at the position.
layout(location = 0) in vec4 a_pos;     // body frame x (forward), y (left), z (up), part
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_body;    // x, y, radius, height
layout(location = 3) in vec2 a_motion;  // heading, walk phase
layout(location = 4) in vec3 a_shirt_a;
layout(location = 5) in vec3 a_shirt_b;
layout(location = 6) in vec3 a_trousers;
layout(location = 7) in vec3 a_skin;
layout(location = 8) in vec4 a_hair;    // rgb, pattern
uniform mat4 u_view;
uniform mat4 u_proj;
uniform vec2 u_swing;                   // leg, arm amplitude (rad)
out vec3 v_body;
out vec3 v_normal_c;
out vec3 v_pos_c;
out float v_z;
flat out int v_part;
flat out vec3 v_shirt_a;
flat out vec3 v_shirt_b;
flat out vec3 v_trousers;
flat out vec3 v_skin;
flat out vec4 v_hair;

// Rotation about the body's y axis through `pivot` (x forward, z up): a
// positive angle swings what hangs below the pivot forward.
vec3 Swing(vec3 p, vec3 pivot, float a) {
  vec3 d = p - pivot;
  return pivot + vec3(d.x * cos(a) - d.z * sin(a), d.y, d.x * sin(a) + d.z * cos(a));
}

void main() {
  int part = int(a_pos.w + 0.5);
  vec3 p = a_pos.xyz;
  vec3 n = a_normal;
  float s = sin(a_motion.y);
  float angle = 0.0;
  vec3 pivot = vec3(0.0);
  if (part == 3 || part == 4) {          // arms swing against the legs
    float side = part == 3 ? 1.0 : -1.0;
    angle = -side * u_swing.y * s;
    pivot = vec3(0.0, side * 0.19, 1.42);
  } else if (part == 5 || part == 6) {
    float side = part == 5 ? 1.0 : -1.0;
    angle = side * u_swing.x * s;
    pivot = vec3(0.0, side * 0.09, 0.88);
  }
  if (angle != 0.0) {
    p = Swing(p, pivot, angle);
    n = Swing(n, vec3(0.0), angle);
  }
  vec3 scale = vec3(a_body.z / 0.25, a_body.z / 0.25, a_body.w / 1.7);
  p *= scale;
  float c = cos(a_motion.x), sn = sin(a_motion.x);
  vec3 world = vec3(a_body.x + c * p.x - sn * p.y, a_body.y + sn * p.x + c * p.y, p.z);
  vec3 world_n = vec3(c * n.x - sn * n.y, sn * n.x + c * n.y, n.z);
  vec4 pc = u_view * vec4(world, 1.0);
  v_z = pc.z;
  v_pos_c = pc.xyz;
  v_normal_c = mat3(u_view) * world_n;
  v_body = a_pos.xyz;
  v_part = part;
  v_shirt_a = a_shirt_a;
  v_shirt_b = a_shirt_b;
  v_trousers = a_trousers;
  v_skin = a_skin;
  v_hair = a_hair;
  gl_Position = u_proj * pc;
}
