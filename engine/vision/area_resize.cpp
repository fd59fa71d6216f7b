#include "engine/vision/area_resize.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace locstudio {

namespace {

// acc[x] += weight * row[x], in blocks of 16 the vectorizer takes whole.
void AddWeightedRow(const std::uint8_t* row, float weight, float* acc, int count) {
  int x = 0;
  for (; x + 16 <= count; x += 16) {
    for (int k = 0; k < 16; ++k) acc[x + k] += weight * static_cast<float>(row[x + k]);
  }
  for (; x < count; ++x) acc[x] += weight * static_cast<float>(row[x]);
}

}  // namespace

std::vector<std::vector<AreaTap>> AreaTaps(int inputs, int outputs) {
  std::vector<std::vector<AreaTap>> taps(outputs);
  const double span = static_cast<double>(inputs) / outputs;
  for (int i = 0; i < outputs; ++i) {
    const double begin = i * span;
    const double end = std::min<double>(inputs, (i + 1) * span);
    for (int k = static_cast<int>(std::floor(begin)); k < end; ++k) {
      const double covered = std::min<double>(end, k + 1) - std::max<double>(begin, k);
      if (covered > 1e-9) taps[i].push_back({k, static_cast<float>(covered / span)});
    }
  }
  return taps;
}

std::vector<float> AreaResizeRgb(const Image& rgb, int size) {
  const int row_values = rgb.width * 3;
  // Rows: `size` rows of width x 3 values.
  std::vector<float> rows(static_cast<std::size_t>(size) * row_values, 0.0f);
  const std::vector<std::vector<AreaTap>> row_taps = AreaTaps(rgb.height, size);
  for (int i = 0; i < size; ++i) {
    float* acc = &rows[static_cast<std::size_t>(i) * row_values];
    for (const AreaTap& tap : row_taps[i]) {
      AddWeightedRow(&rgb.data[static_cast<std::size_t>(tap.source) * row_values], tap.weight, acc, row_values);
    }
  }
  // Columns.
  std::vector<float> out(static_cast<std::size_t>(size) * size * 3, 0.0f);
  const std::vector<std::vector<AreaTap>> column_taps = AreaTaps(rgb.width, size);
  for (int i = 0; i < size; ++i) {
    const float* row = &rows[static_cast<std::size_t>(i) * row_values];
    float* o = &out[static_cast<std::size_t>(i) * size * 3];
    for (int j = 0; j < size; ++j) {
      float r = 0.0f, g = 0.0f, b = 0.0f;
      for (const AreaTap& tap : column_taps[j]) {
        r += tap.weight * row[3 * tap.source];
        g += tap.weight * row[3 * tap.source + 1];
        b += tap.weight * row[3 * tap.source + 2];
      }
      o[3 * j] = r;
      o[3 * j + 1] = g;
      o[3 * j + 2] = b;
    }
  }
  return out;
}

}  // namespace locstudio
