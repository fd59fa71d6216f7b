#pragma once
// PlotRenderer: how the engine has a PlotSpec drawn. The engine declares it
// and never draws a chart itself; a front end hands in an implementation
// (locstudio-batch: Qt Charts offscreen, widgets/plots/qt_plot_renderer.h),
// so no engine target links a GUI toolkit.

#include <string>

#include "engine/core/status.h"
#include "engine/plot/plot_spec.h"

namespace locstudio::plots {

class PlotRenderer {
 public:
  virtual ~PlotRenderer() = default;

  // The bytes of a PNG / SVG file of `spec` drawn at width x height px.
  // Errors: a size outside 16..8192 px (ValidatePlotSize), a spec that fails
  // ValidatePlotSpec, an encoder failure.
  virtual Expected<std::string> RenderPng(const PlotSpec& spec, int width_px, int height_px) const = 0;
  virtual Expected<std::string> RenderSvg(const PlotSpec& spec, int width_px, int height_px) const = 0;
};

}  // namespace locstudio::plots
