#pragma once
// The cells that a scan's endpoints fall in, for one pose, as the
// likelihood-field models read them: endpoints in the base frame (cell
// units, float, padded to a multiple of kEndpointLanes) rotated by (c, s)
// and moved to (px, py) (grid cells, already shifted by the table's
// one-cell border), clamped into [0, width + 1] x [0, height + 1] so that
// off-grid endpoints (and NaN) land on the border, and flattened with a row
// stride of width + 2. The fixed-width inner loop has no memory dependence,
// so it is SIMD at -O2.

#include <cstddef>
#include <cstdint>

namespace locstudio {

inline constexpr std::size_t kEndpointLanes = 8;

inline void EndpointCells(float px, float py, float c, float s, int width, int height, const float* __restrict ex,
                          const float* __restrict ey, std::size_t padded, std::int32_t* __restrict index) {
  const auto xmax = static_cast<float>(width + 1), ymax = static_cast<float>(height + 1);
  const auto istride = static_cast<std::int32_t>(width + 2);
  for (std::size_t k = 0; k < padded; k += kEndpointLanes) {
    for (std::size_t j = 0; j < kEndpointLanes; ++j) {
      const std::size_t b = k + j;
      float fx = px + c * ex[b] - s * ey[b];
      float fy = py + s * ex[b] + c * ey[b];
      fx = fx > 0.0f ? fx : 0.0f;  // also maps NaN to the border
      fy = fy > 0.0f ? fy : 0.0f;
      fx = fx < xmax ? fx : xmax;
      fy = fy < ymax ? fy : ymax;
      index[b] = static_cast<std::int32_t>(fy) * istride + static_cast<std::int32_t>(fx);
    }
  }
}

}  // namespace locstudio
