#version 330 core
// Level k of the texture holds, per 2^k x 2^k block of cells, the most
// occupied known value (int8 max: unknown = -1 loses to any known value).
// A pixel covering c cells reads level ceil(log2 c): one fetch, and every
// cell is inside the block of some pixel, so one-cell walls stay visible.
uniform sampler2D u_cells;
uniform ivec2 u_size;
uniform int u_max_level;
uniform vec4 u_free;
uniform vec4 u_occupied;
uniform vec4 u_unknown;
in vec2 v_cell;
out vec4 o_color;
void main() {
  vec2 fw = fwidth(v_cell);
  float cells_per_px = max(fw.x, fw.y);
  int level = cells_per_px <= 1.0 ? 0 : min(u_max_level, int(ceil(log2(cells_per_px) - 1e-3)));
  ivec2 ic = clamp(ivec2(floor(v_cell)), ivec2(0), u_size - 1) >> level;
  float v = floor(texelFetch(u_cells, ic, level).r * 255.0 + 0.5);
  o_color = v <= 100.0 ? mix(u_free, u_occupied, v / 100.0) : u_unknown;
}
