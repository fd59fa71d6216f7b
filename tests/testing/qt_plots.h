#pragma once
// The Qt Charts plot renderer for tests that write reports or draw plots,
// as locstudio-batch hands it to the report. The test binary's main makes
// the QApplication (tests/testing/qt_test_main.cpp, offscreen).

#include <memory>

#include <gtest/gtest.h>

#include "widgets/plots/qt_plot_renderer.h"

namespace locstudio::testing {

inline const plots::PlotRenderer& PlotRenderer() {
  static const std::unique_ptr<plots::QtPlotRenderer> renderer = [] {
    auto r = plots::QtPlotRenderer::Create();
    if (!r.ok()) ADD_FAILURE() << r.status().ToString();
    return r.ok() ? std::move(*r) : nullptr;
  }();
  return *renderer;
}

}  // namespace locstudio::testing
