# locstudio::plots: charts from plain PlotSpec structs (plot_spec.h, Qt-free)
# rendered headless to PNG/SVG, and as QCharts for the studio (chart_builder.h).
locstudio_add_library(plots
  SOURCES
    plot_spec.cpp
    chart_builder.cpp
    render_plot.cpp
  DEPS locstudio::core Qt6::Charts Qt6::Widgets
  PRIVATE_DEPS Qt6::Svg)
