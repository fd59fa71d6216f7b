#pragma once
// Reading a rendered plot back: the PNG decoded with QImage, and where the
// pixels of one series colour are, so a test can check that the data is
// drawn where it should be (not only that a PNG came out).

#include <QtGui/QImage>

#include <cstdlib>
#include <string>
#include <vector>

#include "engine/plot/plot_spec.h"

namespace locstudio::testing {

struct PixelXY {
  int x = 0, y = 0;  // y grows downwards
};

struct ColourPixels {
  int width = 0, height = 0;  // of the image; 0 when the PNG does not decode
  std::vector<PixelXY> at;
  int min_x() const {
    int m = width;
    for (const auto& p : at) m = std::min(m, p.x);
    return m;
  }
  int max_x() const {
    int m = -1;
    for (const auto& p : at) m = std::max(m, p.x);
    return m;
  }
  // Columns between the first and the last that hold at least one pixel.
  double ColumnCoverage() const {
    if (at.empty()) return 0.0;
    std::vector<bool> hit(static_cast<std::size_t>(width), false);
    for (const auto& p : at) hit[static_cast<std::size_t>(p.x)] = true;
    int n = 0;
    for (int x = min_x(); x <= max_x(); ++x) n += hit[static_cast<std::size_t>(x)] ? 1 : 0;
    return static_cast<double>(n) / static_cast<double>(max_x() - min_x() + 1);
  }
  // Least-squares slope of y over x (pixels): < 0 for a line that rises.
  double Slope() const {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(at.size());
    for (const auto& p : at) sx += p.x, sy += p.y, sxx += double(p.x) * p.x, sxy += double(p.x) * p.y;
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  // Topmost pixel of the colour in columns [x0, x1], or height when none.
  int TopIn(int x0, int x1) const {
    int top = height;
    for (const auto& p : at) {
      if (p.x >= x0 && p.x <= x1) top = std::min(top, p.y);
    }
    return top;
  }
};

// Pixels within `tolerance` (per channel) of `colour`.
inline ColourPixels FindColour(const std::string& png, plots::Color colour, int tolerance = 40) {
  ColourPixels out;
  const QImage image = QImage::fromData(reinterpret_cast<const uchar*>(png.data()), static_cast<int>(png.size()), "PNG")
                           .convertToFormat(QImage::Format_RGB32);
  if (image.isNull()) return out;
  out.width = image.width();
  out.height = image.height();
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      if (std::abs(qRed(p) - colour.r) <= tolerance && std::abs(qGreen(p) - colour.g) <= tolerance &&
          std::abs(qBlue(p) - colour.b) <= tolerance) {
        out.at.push_back({x, y});
      }
    }
  }
  return out;
}

}  // namespace locstudio::testing
