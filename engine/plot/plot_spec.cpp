// PlotSpec helpers (no Qt).

#include "engine/plot/plot_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace locstudio::plots {

std::string Color::HexText() const {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, b);
  return buf;
}

Color PaletteColor(std::size_t i) {
  static constexpr std::uint32_t kTab10[] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                             0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
  return Color::Hex(kTab10[i % 10]);
}

std::string AxisTitle(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " [" + unit + "]";
}

Series CdfSeries(const std::string& name, std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  std::sort(values.begin(), values.end());
  Series s;
  s.name = name;
  const double n = static_cast<double>(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    s.x.push_back(values[i]);
    s.y.push_back(static_cast<double>(i + 1) / n);
  }
  return s;
}

Status ValidatePlotSpec(const PlotSpec& spec) {
  for (const auto& s : spec.series) {
    if (spec.kind == PlotKind::kBars) {
      if (s.y.size() != spec.categories.size()) {
        return InvalidArgument("plot '" + spec.title + "': series '" + s.name + "' has " + std::to_string(s.y.size()) +
                               " bars for " + std::to_string(spec.categories.size()) + " categories");
      }
    } else if (s.x.size() != s.y.size()) {
      return InvalidArgument("plot '" + spec.title + "': series '" + s.name + "' has " + std::to_string(s.x.size()) +
                             " x values and " + std::to_string(s.y.size()) + " y values");
    }
  }
  for (const auto& b : spec.bands) {
    if (b.x.size() != b.y_low.size() || b.x.size() != b.y_high.size()) {
      return InvalidArgument("plot '" + spec.title + "': band '" + b.name + "' has " + std::to_string(b.x.size()) +
                             " x values, " + std::to_string(b.y_low.size()) + " low and " +
                             std::to_string(b.y_high.size()) + " high values");
    }
  }
  if (spec.max_points_per_series < 2) return InvalidArgument("plot '" + spec.title + "': max_points_per_series < 2");
  return Status::Ok();
}

Status ValidatePlotSize(int width_px, int height_px) {
  if (width_px < 16 || width_px > 8192 || height_px < 16 || height_px > 8192) {
    return InvalidArgument("plot size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                           " px is outside 16..8192");
  }
  return Status::Ok();
}

}  // namespace locstudio::plots
