#pragma once
// PlotSpec: a chart as plain data (series, axes, labels, legend), no Qt.
// The engine builds these (engine/report's plots) and has them drawn by a
// PlotRenderer (plot_renderer.h) that the front end hands in; the studio's
// plot docks build the same charts live (widgets/plots/chart_builder.h).
//
//   plots::PlotSpec spec;
//   spec.title = "ATE over time";
//   spec.x_label = "time"; spec.x_unit = "s";
//   spec.y_label = "error"; spec.y_unit = "m";
//   spec.series.push_back({"amcl", t, e});
//   LS_ASSIGN_OR_RETURN(std::string png, renderer.RenderPng(spec, 900, 340));

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"

namespace locstudio::plots {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  static constexpr Color Hex(std::uint32_t rgb) {
    return {static_cast<std::uint8_t>((rgb >> 16) & 0xff), static_cast<std::uint8_t>((rgb >> 8) & 0xff),
            static_cast<std::uint8_t>(rgb & 0xff)};
  }
  std::string HexText() const;  // "#1f77b4"
};

// The "tab10" palette, cycled (the same colours as engine/render's layers).
Color PaletteColor(std::size_t i);

enum class PlotKind {
  kLine,     // y over x; non-finite y values break the line
  kStep,     // a staircase through the points (e.g. an empirical CDF)
  kScatter,  // markers only
  kBars,     // grouped bars: series[s].y[c] is the bar of series s in categories[c]
};

struct Series {
  std::string name;
  std::vector<double> x;  // unused for kBars
  std::vector<double> y;
  std::optional<Color> color;  // default: PaletteColor(index)
};

// A shaded band between two curves (a mean ± its standard deviation),
// drawn under the lines; one legend entry, none when it has no name.
struct Band {
  std::string name;
  std::vector<double> x;
  std::vector<double> y_low, y_high;
  std::optional<Color> color;  // default: PaletteColor(index); drawn translucent
};

struct PlotSpec {
  PlotKind kind = PlotKind::kLine;
  std::string title;
  std::string x_label, x_unit;  // axis title "x_label [x_unit]"
  std::string y_label, y_unit;
  std::vector<Series> series;
  std::vector<Band> bands;              // kLine, kStep
  std::vector<std::string> categories;  // kBars
  bool legend = true;
  bool y_from_zero = false;  // the y axis starts at 0 (errors, counts)
  std::optional<double> y_max;
  // Lines with more points are thinned (min/max per bucket) to this many.
  int max_points_per_series = 4000;
};

// "label [unit]", or "label" without a unit.
std::string AxisTitle(const std::string& label, const std::string& unit);

// The empirical CDF of `values` (non-finite ones dropped): x sorted, y = i/n.
Series CdfSeries(const std::string& name, std::vector<double> values);

// Checks a spec (lengths, categories) without rendering.
Status ValidatePlotSpec(const PlotSpec& spec);
// Checks an image size: 16..8192 px each way.
Status ValidatePlotSize(int width_px, int height_px);

}  // namespace locstudio::plots
