// The Gabor bank against its definition (gabor_bank.h): where each transfer
// function peaks, the gains the parameters imply, and the DFT order of the
// tables.
#include "engine/vision/gabor_bank.h"

#include <cmath>

#include <gtest/gtest.h>

namespace locstudio {
namespace {

int SignedBin(int i, int n) { return i < n / 2 ? i : i - n; }

TEST(GaborBankTest, ScalesAndOrientationsAreThoseOfSection51) {
  const GaborBank bank(80);
  EXPECT_EQ(GaborBank::kFilters, 20);
  EXPECT_EQ(GaborBank::FilterIndex(0, 0), 0);
  EXPECT_EQ(GaborBank::FilterIndex(0, 7), 7);
  EXPECT_EQ(GaborBank::FilterIndex(1, 0), 8);
  EXPECT_EQ(GaborBank::FilterIndex(2, 0), 16);
  EXPECT_EQ(GaborBank::FilterIndex(2, 3), 19);
  const double peaks[] = {0.3, 0.3 / 1.85, 0.3 / (1.85 * 1.85)};
  for (int f = 0; f < GaborBank::kFilters; ++f) {
    const GaborFilter& filter = bank.filter(f);
    EXPECT_EQ(GaborBank::FilterIndex(filter.scale, filter.orientation), f);
    EXPECT_DOUBLE_EQ(filter.peak_frequency, peaks[filter.scale]);
    EXPECT_DOUBLE_EQ(filter.orientation_rad, M_PI * filter.orientation / GaborBank::kOrientations[filter.scale]);
  }
}

// For every filter of the 80- and 96-point banks: the largest gain of the
// table sits at radial frequency f_s and direction theta_j (counterclockwise
// on screen, rows growing downwards), to within the grid's resolution.
TEST(GaborBankTest, EachTransferPeaksAtItsScaleFrequencyAndOrientation) {
  for (int n : {80, 96}) {
    const GaborBank bank(n);
    for (int f = 0; f < GaborBank::kFilters; ++f) {
      const GaborFilter& filter = bank.filter(f);
      const float* transfer = bank.transfer(f);
      int best = 0;
      for (int i = 1; i < n * n; ++i) {
        if (transfer[i] > transfer[best]) best = i;
      }
      const double u = SignedBin(best % n, n);
      const double v = SignedBin(best / n, n);
      const double radius_bins = std::hypot(u, v);
      const double direction = std::atan2(-v, u);  // on screen, y up
      SCOPED_TRACE(::testing::Message() << "n " << n << " scale " << filter.scale << " orientation "
                                        << filter.orientation << " peak bin (" << u << ", " << v << ")");
      EXPECT_NEAR(radius_bins, filter.peak_frequency * n, 1.0);
      EXPECT_NEAR(std::remainder(direction - filter.orientation_rad, 2 * M_PI), 0.0,
                  1.0 / (filter.peak_frequency * n) + 1e-9);
      EXPECT_GT(transfer[best], 0.97f);
    }
  }
}

// Hand-computed from the parameters: gain 1 at the centre; neighbouring
// orientations cross at exp(-2 pi (16 / 32^2) pi^2) = 0.37948 for 8 and for
// 4 orientations; half gain radially at f_s (1 +- sqrt(ln 2 / 3.5)).
TEST(GaborBankTest, GainsAreThoseTheParametersImply) {
  const GaborBank bank(80);
  for (int f : {0, 5, 8, 16, 18}) {
    const GaborFilter& filter = bank.filter(f);
    const double fs = filter.peak_frequency;
    const double step = M_PI / GaborBank::kOrientations[filter.scale];
    const auto at = [&](double radius, double direction) {
      return GaborBank::Gain(filter, radius * std::cos(direction), -radius * std::sin(direction));
    };
    EXPECT_NEAR(at(fs, filter.orientation_rad), 1.0, 1e-12);
    EXPECT_NEAR(at(fs, filter.orientation_rad + step), 0.37948, 1e-5);
    EXPECT_NEAR(at(fs, filter.orientation_rad - step), 0.37948, 1e-5);
    const double half = std::sqrt(std::log(2.0) / 3.5);
    EXPECT_NEAR(at(fs * (1 + half), filter.orientation_rad), 0.5, 1e-12);
    EXPECT_NEAR(at(fs * (1 - half), filter.orientation_rad), 0.5, 1e-12);
    // One lobe: the opposite frequency is not passed (exp(-2 pi b_s pi^2) <= 2e-7).
    EXPECT_LT(at(fs, filter.orientation_rad + M_PI), 1e-6);
  }
}

// The tables are in the DFT's unshifted order: bin (row 0, col 0.3 n) is
// filter 0's centre, its mirror bin (col n - 0.3 n) the rejected lobe.
TEST(GaborBankTest, TransferTablesAreInUnshiftedDftOrder) {
  const int n = 80;
  const GaborBank bank(n);
  const float* transfer = bank.transfer(0);
  EXPECT_NEAR(transfer[24], 1.0f, 1e-6f);  // (u, v) = (24 / 80, 0) = (0.3, 0)
  EXPECT_LT(transfer[n - 24], 1e-8f);
  // Filter 4 of scale 0: theta = pi / 2, a wave going up the screen, v < 0.
  const float* up = bank.transfer(GaborBank::FilterIndex(0, 4));
  EXPECT_NEAR(up[(n - 24) * n], 1.0f, 1e-6f);
  EXPECT_LT(up[24 * n], 1e-8f);
  for (int row : {0, 3, 41, 79}) {
    for (int col : {0, 7, 40, 66}) {
      EXPECT_FLOAT_EQ(
          transfer[row * n + col],
          static_cast<float>(GaborBank::Gain(bank.filter(0), SignedBin(col, n) / 80.0, SignedBin(row, n) / 80.0)));
    }
  }
}

}  // namespace
}  // namespace locstudio
