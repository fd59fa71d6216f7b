#pragma once
// Golden-image comparison by tiles: the images are cut into 16 x 16 px
// tiles, and a tile fails when more than kMaxDifferingPerTile of its pixels
// differ from the golden one by more than kTolerance in a channel, or its
// mean difference exceeds kMaxTileMean. A whole-image budget (the old 1 % of
// pixels) lets a small missing part pass — a GT marker is ~0.1 % of a
// 320 x 240 render —; a tile budget does not.

#include <algorithm>
#include <cstdlib>
#include <string>

#include "engine/sensors/image.h"

namespace locstudio::testing {

struct TileBudget {
  int tile_px = 16;
  int tolerance = 32;  // per channel, of 255
  int max_differing_per_tile = 3;
  double max_tile_mean = 4.0;  // mean of the per-pixel worst channel difference
};

struct GoldenDiff {
  int tiles = 0;
  int failing_tiles = 0;
  std::size_t differing_pixels = 0;  // worst channel > tolerance, whole image
  Image mask;                        // 255 at differing pixels, 96 over failing tiles
  bool matches() const { return failing_tiles == 0; }
  std::string Describe() const {
    return std::to_string(failing_tiles) + " of " + std::to_string(tiles) + " tiles differ (" +
           std::to_string(differing_pixels) + " pixels off by more than the tolerance)";
  }
};

// Both images RGB of the same size (checked by the caller).
inline GoldenDiff CompareTiles(const Image& actual, const Image& golden, const TileBudget& budget = {}) {
  GoldenDiff d;
  const int w = actual.width, h = actual.height;
  d.mask.width = w;
  d.mask.height = h;
  d.mask.channels = 1;
  d.mask.data.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  auto worst_at = [&](int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3;
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int{actual.data[i + c]} - int{golden.data[i + c]}));
    return worst;
  };
  for (int ty = 0; ty < h; ty += budget.tile_px) {
    for (int tx = 0; tx < w; tx += budget.tile_px) {
      const int x1 = std::min(w, tx + budget.tile_px), y1 = std::min(h, ty + budget.tile_px);
      int differing = 0;
      double sum = 0.0;
      for (int y = ty; y < y1; ++y) {
        for (int x = tx; x < x1; ++x) {
          const int worst = worst_at(x, y);
          sum += worst;
          if (worst > budget.tolerance) {
            ++differing;
            d.mask.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = 255;
          }
        }
      }
      ++d.tiles;
      d.differing_pixels += static_cast<std::size_t>(differing);
      const double mean = sum / static_cast<double>((x1 - tx) * (y1 - ty));
      if (differing <= budget.max_differing_per_tile && mean <= budget.max_tile_mean) continue;
      ++d.failing_tiles;
      for (int y = ty; y < y1; ++y) {
        for (int x = tx; x < x1; ++x) {
          auto& m =
              d.mask.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
          m = std::max<std::uint8_t>(m, 96);
        }
      }
    }
  }
  return d;
}

}  // namespace locstudio::testing
