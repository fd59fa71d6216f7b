#pragma once
// A PlotSpec (engine/plot) as a QChart, for the studio's
// plot docks (put it in a QChartView) and for the headless renderer.

#include "engine/plot/plot_spec.h"

class QChart;

namespace locstudio::plots {

// A new chart (owned by the caller, e.g. handed to a QChartView) with the
// spec's series, axes, titles and legend. The spec must pass
// ValidatePlotSpec; invalid series are skipped.
QChart* BuildChart(const PlotSpec& spec);

}  // namespace locstudio::plots
