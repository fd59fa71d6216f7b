// GistExtractor against a plain reference written from the definition in
// gist.h alone: double precision, textbook DFTs (no OpenCV, no CCS
// packing), on a small grid (16 px image, 4 px padding).
#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "engine/vision/area_resize.h"
#include "engine/vision/gist.h"
#include "tests/vision/gist_images.h"

namespace locstudio {
namespace {

using Complex = std::complex<double>;
using Grid = std::vector<Complex>;  // n x n, row-major

int SignedBin(int i, int n) { return i < n / 2 ? i : i - n; }

// The 2-D DFT by its sum, one axis at a time; inverse = true divides by n^2.
Grid Dft(const Grid& in, int n, bool inverse) {
  const double sign = inverse ? 1.0 : -1.0;
  Grid rows(in.size()), out(in.size());
  for (int r = 0; r < n; ++r) {
    for (int k = 0; k < n; ++k) {
      Complex sum = 0;
      for (int x = 0; x < n; ++x) sum += in[r * n + x] * std::polar(1.0, sign * 2 * M_PI * k * x / n);
      rows[r * n + k] = sum;
    }
  }
  for (int c = 0; c < n; ++c) {
    for (int k = 0; k < n; ++k) {
      Complex sum = 0;
      for (int y = 0; y < n; ++y) sum += rows[y * n + c] * std::polar(1.0, sign * 2 * M_PI * k * y / n);
      out[k * n + c] = inverse ? sum / static_cast<double>(n * n) : sum;
    }
  }
  return out;
}

// Multiplies the spectrum of `in` by gain(u, v) (u, v in cycles/pixel).
template <typename Gain>
Grid Filter(const Grid& in, int n, Gain gain) {
  Grid spectrum = Dft(in, n, false);
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      spectrum[row * n + col] *=
          gain(static_cast<double>(SignedBin(col, n)) / n, static_cast<double>(SignedBin(row, n)) / n);
    }
  }
  return Dft(spectrum, n, true);
}

std::vector<double> ReferenceGist(const Image& rgb, const GistConfig& config) {
  const int size = config.image_size_px, boundary = config.boundary_px, n = size + 2 * boundary;
  // 1-2. Resize (area_resize.h, tested against OpenCV), range to [0, 255].
  const std::vector<float> resized = AreaResizeRgb(rgb, size);
  double lo = 1e300, hi = -1e300;
  for (float v : resized) lo = std::min<double>(lo, v), hi = std::max<double>(hi, v);
  // 3. Mirror padding (edge pixel repeated), then 4. log.
  std::vector<Grid> channels(3, Grid(n * n));
  const auto mirror = [size](int i) { return i < 0 ? -i - 1 : (i >= size ? 2 * size - i - 1 : i); };
  for (int c = 0; c < 3; ++c) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const double v = resized[(mirror(y - boundary) * size + mirror(x - boundary)) * 3 + c];
        channels[c][y * n + x] = std::log(1.0 + (v - lo) * 255.0 / (hi - lo));
      }
    }
  }
  // 4. Whitening and local contrast normalization; s1 in cycles/pixel.
  const double s1 = config.prefilter_fc / std::sqrt(std::log(2.0)) / size;
  const auto lowpass = [s1](double u, double v) { return std::exp(-(u * u + v * v) / (s1 * s1)); };
  for (Grid& channel : channels) {
    const Grid low = Filter(channel, n, lowpass);
    for (int i = 0; i < n * n; ++i) channel[i] = channel[i].real() - low[i].real();
  }
  Grid luminance_squared(n * n);
  for (int i = 0; i < n * n; ++i) {
    const double mean = (channels[0][i].real() + channels[1][i].real() + channels[2][i].real()) / 3.0;
    luminance_squared[i] = mean * mean;
  }
  const Grid contrast = Filter(luminance_squared, n, lowpass);
  for (Grid& channel : channels) {
    for (int i = 0; i < n * n; ++i) channel[i] = channel[i].real() / (0.2 + std::sqrt(std::abs(contrast[i].real())));
  }
  // 5-6. Gabor magnitudes, tile means of the central part, in gist.h's layout.
  const GaborBank bank(n);
  const int tile = size / kGistTiles;
  std::vector<double> gist(kGistSize, 0.0);
  for (int c = 0; c < 3; ++c) {
    for (int f = 0; f < kGistFilters; ++f) {
      const Grid response =
          Filter(channels[c], n, [&](double u, double v) { return GaborBank::Gain(bank.filter(f), u, v); });
      for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
          gist[GistValueIndex(c, f, y / tile, x / tile)] +=
              std::abs(response[(y + boundary) * n + x + boundary]) / (tile * tile);
        }
      }
    }
  }
  return gist;
}

TEST(GistReferenceTest, ExtractorEqualsThePlainDefinition) {
  GistConfig config;
  config.image_size_px = 16;
  config.boundary_px = 4;
  const Expected<GistExtractor> extractor = GistExtractor::Create(config);
  ASSERT_TRUE(extractor.ok()) << extractor.status().ToString();
  for (std::uint64_t seed : {31, 32}) {
    const Image image = testing::SceneImage(64, 48, seed);
    const Expected<GistDescriptor> gist = extractor.value().Compute(image);
    ASSERT_TRUE(gist.ok()) << gist.status().ToString();
    const std::vector<double> expected = ReferenceGist(image, config);
    double largest = 0.0;
    for (double v : expected) largest = std::max(largest, v);
    ASSERT_GT(largest, 0.0);
    for (int i = 0; i < kGistSize; ++i) {
      EXPECT_NEAR(gist.value().values[i], expected[i], 1e-4 * largest) << "value " << i << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace locstudio
