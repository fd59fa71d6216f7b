#pragma once
// The GIST descriptor of a colour keyframe, as "A Study of Sensor-Fusion
// Mechanism for Mobile Robot Global Localization" (Chen et al.) describes it
// in section 5.1: the image in 4 x 4 tiles, each tile the average of Gabor
// filter responses at [8, 8, 4] orientations per scale (3 scales) in each of
// the R, G, B channels, 4 * 4 * (8 + 8 + 4) * 3 = 960 values. The descriptor
// itself is Oliva and Torralba's (IJCV 42(3), 2001, and their reference
// implementation); one Compute():
//
//  1. resizes the image to image_size_px x image_size_px (area averaging,
//     area_resize.h; the whole field of view is kept, the aspect ratio is
//     not);
//  2. scales its intensities to [0, 255] (one minimum and maximum over all
//     three channels, so the colour balance is kept);
//  3. pads it by boundary_px on every side, mirroring the edge (edge pixel
//     repeated), to an N x N grid, N = image_size_px + 2 boundary_px;
//  4. pre-filters it: I = log(1 + I); whitening I_w = I - L(I); local contrast
//     normalization I_n = I_w / (0.2 + sqrt(|L(mean_c(I_w)^2)|)), where L is
//     the Gaussian low-pass exp(-(u^2 + v^2) / s1^2), s1 = prefilter_fc /
//     sqrt(ln 2) cycles per image width, and mean_c the mean over the three
//     channels (the normalization divides every channel by the same local
//     luminance contrast);
//  5. takes each channel's DFT once and, for each of the 20 Gabor transfer
//     functions (gabor_bank.h), multiplies, inverts and takes the magnitude
//     |I_n * g| of the complex response;
//  6. averages that magnitude over each of the 4 x 4 tiles of the central
//     image_size_px x image_size_px part (the padding is dropped).
//
// Retrieval compares descriptors by the L2 distance (Eq. 1 with p = 2,
// gist_index.h).
//
// Layout of the 960 values (pinned by tests/vision/gist_test.cpp):
//
//   index = ((channel * 20 + filter) * 4 + tile_row) * 4 + tile_col
//
//   channel   0 = R, 1 = G, 2 = B (slowest: each channel's 320 values are one
//             grey-level GIST of that channel)
//   filter    GaborBank::FilterIndex(scale, orientation): scale 0 (finest)
//             orientations 0..7, scale 1 orientations 0..7, scale 2
//             orientations 0..3
//   tile_row  0 = top row of tiles, tile_col 0 = left column (fastest)
//
// What the paper leaves open, and what we chose:
//  - image size: 64 x 64 (16 x 16 pixel tiles). The filters are defined in
//    cycles per pixel, so the working size sets what they see: at 64 the
//    three scales have periods of 3.3, 6.2 and 11.4 pixels, 19, 10 and 5.6
//    cycles per image width. Each filter costs one inverse DFT per channel
//    (60 in all, most of the time), so the grid size sets the cost: 64 keeps
//    a 640 x 480 keyframe within its 5 ms budget (bench/gist_bench.cpp);
//    128, the reference's default, is a config value away at about 4 times
//    the cost.
//  - boundary: 8 pixels of mirror padding (an 80-point DFT, a fast size).
//    The coarsest filter's envelope has a standard deviation of about 5
//    pixels, so its wrap-around reaches the outer pixels of the border
//    tiles a little: against the reference's 32 pixels, descriptors differ
//    by about 2 % of their length (tests/vision/gist_test.cpp), a tenth of
//    what a 2 degree turn of the camera changes. The pre-filter runs on the
//    same padded grid (the reference crops after it and pads again; both
//    mirror, and the low-pass reaches about 3 pixels, so the two agree away
//    from the grid's edge).
//  - filter bandwidths: the reference's (gabor_bank.h).
//  - pre-filter: fc = 4 cycles per image, the reference's default.
//  - colour: the reference is grey-level; the paper's RGB is per-channel
//    filtering after a joint pre-filter, as in the colour variant of the
//    descriptor.

#include <array>
#include <memory>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/sensors/image.h"
#include "engine/vision/gabor_bank.h"

namespace locstudio {

inline constexpr int kGistTiles = 4;     // per side
inline constexpr int kGistChannels = 3;  // R, G, B
inline constexpr int kGistFilters = GaborBank::kFilters;
inline constexpr int kGistSize = kGistChannels * kGistFilters * kGistTiles * kGistTiles;  // 960
static_assert(kGistSize == 960, "section 5.1: 4 * 4 * (8 + 8 + 4) * 3");

// The position of one value in a GistDescriptor (layout above).
constexpr int GistValueIndex(int channel, int filter, int tile_row, int tile_col) {
  return ((channel * kGistFilters + filter) * kGistTiles + tile_row) * kGistTiles + tile_col;
}

struct GistConfig {
  int image_size_px = 64;     // side of the square the image is resized to; a multiple of 4
  int boundary_px = 8;        // mirror padding on each side before filtering
  double prefilter_fc = 4.0;  // whitening low-pass cut-off, cycles per image width

  bool operator==(const GistConfig&) const = default;
  static const FieldTable<GistConfig>& Fields();
  Status Validate() const;  // what the table's ranges cannot say (ValidateConfig runs both)
};

struct GistDescriptor {
  std::array<float, kGistSize> values{};  // layout above
};

// Holds the filter bank of one config (built once); Compute() is const and
// may run on several threads at once.
class GistExtractor {
 public:
  static Expected<GistExtractor> Create(const GistConfig& config);

  // `rgb`: 3 channels (R, G, B), 8 bits. Anything else is kInvalidArgument.
  Expected<GistDescriptor> Compute(const Image& rgb) const;

  const GistConfig& config() const { return config_; }
  const GaborBank& bank() const;
  int grid_px() const { return config_.image_size_px + 2 * config_.boundary_px; }

 private:
  struct Filters;  // the bank and the pre-filter's low-pass, as the DFTs take them
  GistExtractor(const GistConfig& config, std::shared_ptr<const Filters> filters)
      : config_(config), filters_(std::move(filters)) {}

  GistConfig config_;
  std::shared_ptr<const Filters> filters_;
};

}  // namespace locstudio
