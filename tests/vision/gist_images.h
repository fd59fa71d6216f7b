#pragma once
// Synthetic RGB images for the GIST tests and benchmark.

#include <cstdint>

#include "engine/sensors/image.h"

namespace locstudio::testing {

// An indoor-looking scene: a vertical gradient, coloured boxes, a few lines
// and discs, all drawn from `seed`.
Image SceneImage(int width, int height, std::uint64_t seed);

// `image` rotated by angle_rad (counterclockwise on screen) about its centre
// and moved by (dx_px, dy_px), bilinear, the edge pixels repeated outside.
Image Warped(const Image& image, double angle_rad, double dx_px, double dy_px);

// A grey image, flat at 128 except inside tile (tile_row, tile_col) of a 4 x 4
// grid, which holds a sinusoid of frequency frequency_cpp (cycles/pixel)
// along direction theta_rad (counterclockwise on screen from the x axis).
Image GratingInTile(int size_px, int tile_row, int tile_col, double frequency_cpp, double theta_rad);

}  // namespace locstudio::testing
