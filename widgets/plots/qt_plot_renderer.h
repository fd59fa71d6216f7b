#pragma once
// The Qt Charts PlotRenderer: a PlotSpec laid out as a QChart
// (chart_builder.h) and painted into a QImage (PNG) or a QSvgGenerator
// (SVG). The header is Qt-free, so locstudio-batch can hand one to the
// engine's report without Qt in its own headers.
//
// Text is set in the bundled DejaVu Sans (resources/fonts), not a system
// font. Needs a QApplication, made by the program (locstudio-batch's main makes
// one on the offscreen platform, so no display is needed): Create() fails
// without one. Render from the thread that owns it.

#include <memory>
#include <string>

#include "engine/plot/plot_renderer.h"

namespace locstudio::plots {

class QtPlotRenderer final : public PlotRenderer {
 public:
  // Error when no QApplication exists (a QCoreApplication or
  // QGuiApplication is not enough for Qt Charts).
  static Expected<std::unique_ptr<QtPlotRenderer>> Create();

  Expected<std::string> RenderPng(const PlotSpec& spec, int width_px, int height_px) const override;
  Expected<std::string> RenderSvg(const PlotSpec& spec, int width_px, int height_px) const override;

 private:
  explicit QtPlotRenderer(std::string font_family) : font_family_(std::move(font_family)) {}
  std::string font_family_;  // the bundled font as Qt names it
};

}  // namespace locstudio::plots
