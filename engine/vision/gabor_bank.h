#pragma once
// The Gabor filter bank of the GIST descriptor (Oliva and Torralba, "Modeling
// the shape of the scene: a holistic representation of the spatial envelope",
// IJCV 42(3), 2001), with the three scales and [8, 8, 4] orientations per
// scale of "A Study of Sensor-Fusion Mechanism for Mobile Robot Global
// Localization", section 5.1.
//
// Each filter is a transfer function on the frequency plane, a Gaussian in
// polar coordinates (f, phi) around its centre, with the parameters of the
// authors' reference definition:
//
//   G_s,j(f, phi) = exp(-10 a (f / f_s - 1)^2 - 2 pi b_s wrap(phi + theta_j)^2)
//
//   a = 0.35                      radial width (half gain at f = f_s (1 +- 0.445))
//   f_s = 0.3 / 1.85^s            peak frequency of scale s = 0, 1, 2, cycles/pixel
//   b_s = 16 o_s^2 / 32^2         angular width; neighbouring orientations cross at
//                                 gain exp(-2 pi b_s (pi / o_s)^2) = 0.379 for every o_s
//   theta_j = pi j / o_s          orientation j = 0 .. o_s - 1 of scale s (o_s = 8, 8, 4)
//
// with f = |(u, v)| and phi = atan2(v, u) for the frequency (u, v) in cycles
// per pixel along image columns (x, rightwards) and rows (y, downwards), and
// wrap() into [-pi, pi]. Filter (s, j) peaks at (u, v) = f_s (cos theta_j,
// -sin theta_j): a wave whose direction is theta_j counterclockwise from the
// x axis as the image is seen on screen (theta 0: vertical crests; pi/2:
// horizontal crests). A filter covers one lobe of the plane (one sign of its
// frequency), so the filtered image is complex and its magnitude is the local
// energy at that scale and orientation.

#include <array>
#include <vector>

namespace locstudio {

struct GaborFilter {
  int scale = 0;                // 0 = finest
  int orientation = 0;          // j, 0 .. orientations of the scale - 1
  double peak_frequency = 0.0;  // f_s, cycles/pixel
  double orientation_rad = 0;   // theta_j
  double angular_width = 0.0;   // b_s
};

class GaborBank {
 public:
  static constexpr int kScales = 3;
  static constexpr std::array<int, kScales> kOrientations = {8, 8, 4};
  static constexpr int kFilters = 8 + 8 + 4;
  static constexpr double kRadialWidth = 0.35;  // a

  // The bank for a size_px x size_px DFT grid (size_px even, >= 8).
  explicit GaborBank(int size_px);

  // The filter of orientation j of scale s is filter FilterIndex(s, j):
  // scales in order, orientations in order within a scale.
  static int FilterIndex(int scale, int orientation);
  // The definition above at frequency (u, v), cycles/pixel.
  static double Gain(const GaborFilter& filter, double u, double v);

  int size_px() const { return size_px_; }
  const GaborFilter& filter(int index) const { return filters_[index]; }
  // The transfer function of filter `index` in the DFT's own (unshifted)
  // order: element row * size_px + col is the gain at (u, v) = (k(col),
  // k(row)) / size_px, k(i) = i for i < size_px / 2, else i - size_px.
  const float* transfer(int index) const { return transfers_[index].data(); }

 private:
  int size_px_ = 0;
  std::array<GaborFilter, kFilters> filters_;
  std::array<std::vector<float>, kFilters> transfers_;
};

}  // namespace locstudio
