// GIST as "A Study of Sensor-Fusion Mechanism for Mobile Robot Global
// Localization", section 5.1, describes it; the steps are numbered as in
// gist.h.
#include "engine/vision/gist.h"

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/vision/area_resize.h"

namespace locstudio {

namespace {

int SignedBin(int i, int n) { return i < n / 2 ? i : i - n; }

// The Gaussian low-pass of step 4 on an n x n grid, s1 in bins, packed as
// OpenCV's real DFT packs a spectrum (CCS), so that cv::mulSpectrums applies
// it. L is real and even, so it is the spectrum of a real signal: that
// signal, transformed forwards, gives L in that packing.
cv::Mat PackedLowPass(int n, double s1_bins) {
  cv::Mat spectrum(n, n, CV_32FC2);
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double fx = SignedBin(col, n);
      const double fy = SignedBin(row, n);
      spectrum.at<cv::Vec2f>(row, col) = {static_cast<float>(std::exp(-(fx * fx + fy * fy) / (s1_bins * s1_bins))),
                                          0.0f};
    }
  }
  cv::Mat signal;
  cv::dft(spectrum, signal, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  cv::Mat packed;
  cv::dft(signal, packed);
  return packed;
}

// L(image) through the packed low-pass.
cv::Mat LowPass(const cv::Mat& image, const cv::Mat& packed_lowpass) {
  cv::Mat spectrum;
  cv::dft(image, spectrum);
  cv::mulSpectrums(spectrum, packed_lowpass, spectrum, 0);
  cv::Mat out;
  cv::dft(spectrum, out, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  return out;
}

// Step 4 on the three padded channels, in place.
void PreFilter(std::array<cv::Mat, 3>& channels, const cv::Mat& packed_lowpass) {
  for (cv::Mat& channel : channels) {
    cv::log(channel + 1.0f, channel);
    channel -= LowPass(channel, packed_lowpass);
  }
  cv::Mat luminance = (channels[0] + channels[1] + channels[2]) * (1.0f / 3.0f);
  cv::Mat contrast = cv::abs(LowPass(luminance.mul(luminance), packed_lowpass));
  cv::sqrt(contrast, contrast);
  contrast += 0.2f;
  for (cv::Mat& channel : channels) cv::divide(channel, contrast, channel);
}

// Step 6: the mean of |response| over each of the 4 x 4 tiles of the
// central size x size part of `response`, an unscaled inverse DFT on an
// n x n grid (hence the 1 / n^2), into out[tile_row * 4 + tile_col]. Area
// resampling by a whole factor is the block mean.
void TileMeans(const cv::Mat& response, int boundary, int size, float* out) {
  std::array<cv::Mat, 2> parts;
  cv::split(response(cv::Rect(boundary, boundary, size, size)), parts.data());
  cv::Mat magnitude;
  cv::magnitude(parts[0], parts[1], magnitude);
  cv::Mat tiles(kGistTiles, kGistTiles, CV_32F, out);
  cv::resize(magnitude, tiles, tiles.size(), 0, 0, cv::INTER_AREA);
  tiles *= 1.0 / (static_cast<double>(response.rows) * response.rows);
}

}  // namespace

struct GistExtractor::Filters {
  explicit Filters(int n) : bank(n) {}

  GaborBank bank;
  std::vector<cv::Mat> transfers;  // the bank's gains as CV_32FC2 (gain, gain), for cv::multiply
  cv::Mat packed_lowpass;          // L of step 4 (CCS)
};

const FieldTable<GistConfig>& GistConfig::Fields() {
  using C = GistConfig;
  static const auto table =
      FieldTable<C>()
          .Int("image_size", &C::image_size_px, "px", 16, 1024,
               "side of the square each keyframe is resized to before filtering (a multiple of 4)")
          .Int("boundary", &C::boundary_px, "px", 0, 256, "mirror padding on each side of the resized image")
          .Double("prefilter_fc", &C::prefilter_fc, "cycles/image", 0.5, 64,
                  "cut-off of the whitening low-pass, in cycles per image width");
  return table;
}

Status GistConfig::Validate() const {
  if (image_size_px % kGistTiles != 0) {
    return InvalidArgument("image_size: " + std::to_string(image_size_px) + " is not a multiple of " +
                           std::to_string(kGistTiles) + " (the tiles must be equal)");
  }
  if (boundary_px > image_size_px) {
    return InvalidArgument("boundary: " + std::to_string(boundary_px) + " px is more than the image_size of " +
                           std::to_string(image_size_px) + " px it mirrors");
  }
  return Status::Ok();
}

Expected<GistExtractor> GistExtractor::Create(const GistConfig& config) {
  if (Status valid = ValidateConfig(config, "gist"); !valid.ok()) return valid;
  const int n = config.image_size_px + 2 * config.boundary_px;
  const double s1_bins = config.prefilter_fc / std::sqrt(std::log(2.0)) * n / config.image_size_px;
  auto filters = std::make_shared<Filters>(n);
  for (int f = 0; f < kGistFilters; ++f) {
    const cv::Mat gain(n, n, CV_32F, const_cast<float*>(filters->bank.transfer(f)));
    cv::Mat paired;
    cv::merge(std::vector<cv::Mat>{gain, gain}, paired);
    filters->transfers.push_back(paired);
  }
  filters->packed_lowpass = PackedLowPass(n, s1_bins);
  return GistExtractor(config, std::move(filters));
}

const GaborBank& GistExtractor::bank() const { return filters_->bank; }

Expected<GistDescriptor> GistExtractor::Compute(const Image& rgb) const {
  if (rgb.empty()) return InvalidArgument("GIST of an empty image");
  if (rgb.channels != 3 || rgb.type != PixelType::kU8) {
    return InvalidArgument("GIST needs an 8-bit RGB image, got " + std::to_string(rgb.channels) + " channel(s)" +
                           (rgb.type == PixelType::kU8 ? "" : " of more than 8 bits"));
  }
  if (rgb.data.size() != static_cast<std::size_t>(rgb.width) * rgb.height * 3) {
    return InvalidArgument("GIST: image buffer holds " + std::to_string(rgb.data.size()) + " bytes, " +
                           std::to_string(rgb.width) + " x " + std::to_string(rgb.height) + " RGB needs " +
                           std::to_string(static_cast<std::size_t>(rgb.width) * rgb.height * 3));
  }
  const int size = config_.image_size_px;
  const int boundary = config_.boundary_px;

  // 1. Resize (area averaging) to size x size.
  std::vector<float> resized = AreaResizeRgb(rgb, size);
  cv::Mat image(size, size, CV_32FC3, resized.data());

  // 2. Intensities to [0, 255], one range for the three channels. A flat
  // image has no structure: it stays 0 and gives the zero descriptor.
  double lo = 0, hi = 0;
  cv::minMaxLoc(image.reshape(1), &lo, &hi);
  image = (image - cv::Scalar::all(lo)) * (hi > lo ? 255.0 / (hi - lo) : 0.0);

  // 3. Mirror padding to n x n.
  cv::Mat padded;
  cv::copyMakeBorder(image, padded, boundary, boundary, boundary, boundary, cv::BORDER_REFLECT);
  std::array<cv::Mat, 3> channels;
  cv::split(padded, channels.data());

  // 4. Pre-filter: whitening and local contrast normalization.
  PreFilter(channels, filters_->packed_lowpass);

  // 5-6. Per channel one DFT; per filter product, inverse, |.|, tile means.
  GistDescriptor descriptor;
  cv::Mat spectrum, product, response;
  for (int c = 0; c < kGistChannels; ++c) {
    cv::dft(channels[c], spectrum, cv::DFT_COMPLEX_OUTPUT);
    for (int f = 0; f < kGistFilters; ++f) {
      cv::multiply(spectrum, filters_->transfers[f], product);
      cv::dft(product, response, cv::DFT_INVERSE);
      TileMeans(response, boundary, size, &descriptor.values[GistValueIndex(c, f, 0, 0)]);
    }
  }
  return descriptor;
}

}  // namespace locstudio
