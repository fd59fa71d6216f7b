#include "engine/vision/gabor_bank.h"

#include <cmath>
#include <numbers>

#include "engine/core/check.h"

namespace locstudio {

namespace {

constexpr double kPi = std::numbers::pi;

// Signed frequency of DFT bin i on an n-point axis, in bins.
int SignedBin(int i, int n) { return i < n / 2 ? i : i - n; }

}  // namespace

int GaborBank::FilterIndex(int scale, int orientation) {
  LS_CHECK(scale >= 0 && scale < kScales) << "scale " << scale;
  LS_CHECK(orientation >= 0 && orientation < kOrientations[scale]) << "orientation " << orientation;
  int index = orientation;
  for (int s = 0; s < scale; ++s) index += kOrientations[s];
  return index;
}

double GaborBank::Gain(const GaborFilter& filter, double u, double v) {
  const double f = std::hypot(u, v);
  double phi = std::atan2(v, u) + filter.orientation_rad;
  if (phi > kPi) phi -= 2 * kPi;
  if (phi < -kPi) phi += 2 * kPi;
  const double radial = f / filter.peak_frequency - 1.0;
  return std::exp(-10.0 * kRadialWidth * radial * radial - 2.0 * kPi * filter.angular_width * phi * phi);
}

GaborBank::GaborBank(int size_px) : size_px_(size_px) {
  LS_CHECK(size_px >= 8 && size_px % 2 == 0) << "Gabor bank size " << size_px;
  for (int s = 0; s < kScales; ++s) {
    const int orientations = kOrientations[s];
    for (int j = 0; j < orientations; ++j) {
      GaborFilter& filter = filters_[FilterIndex(s, j)];
      filter.scale = s;
      filter.orientation = j;
      filter.peak_frequency = 0.3 / std::pow(1.85, s);
      filter.orientation_rad = kPi * j / orientations;
      filter.angular_width = 16.0 * orientations * orientations / (32.0 * 32.0);
    }
  }
  const double n = size_px;
  for (int index = 0; index < kFilters; ++index) {
    std::vector<float>& transfer = transfers_[index];
    transfer.resize(static_cast<std::size_t>(size_px) * size_px);
    for (int row = 0; row < size_px; ++row) {
      const double v = SignedBin(row, size_px) / n;
      for (int col = 0; col < size_px; ++col) {
        const double u = SignedBin(col, size_px) / n;
        transfer[static_cast<std::size_t>(row) * size_px + col] = static_cast<float>(Gain(filters_[index], u, v));
      }
    }
  }
}

}  // namespace locstudio
