#pragma once
// Area-averaging resize of an 8-bit RGB image to a size x size square, in
// float: each output pixel is the mean of the source area it covers, the
// pixels at its edges weighted by the part of them it covers (what
// cv::resize's INTER_AREA computes; that generic path is slow for
// non-integer ratios such as 480 -> 64, so GIST's step 1 uses this one).
// Separable: source rows are combined into `size` rows first (whole rows of
// contiguous bytes), then columns.

#include <vector>

#include "engine/sensors/image.h"

namespace locstudio {

struct AreaTap {
  int source = 0;       // source pixel index along the axis
  float weight = 0.0f;  // the covered part of it over the output pixel's span
};

// For each of `outputs` pixels spanning `inputs` source pixels, the source
// pixels it covers; the weights of each sum to 1.
std::vector<std::vector<AreaTap>> AreaTaps(int inputs, int outputs);

// `rgb` (3 channels, 8 bits, checked by the caller) to size x size x 3
// floats, row-major, channels interleaved.
std::vector<float> AreaResizeRgb(const Image& rgb, int size);

}  // namespace locstudio
