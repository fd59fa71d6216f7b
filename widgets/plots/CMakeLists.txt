# locstudio::plots: Qt Charts over the engine's PlotSpec (engine/plot): the
# QtPlotRenderer that draws PNG/SVG headless (qt_plot_renderer.h, handed to
# the report by locstudio-batch) and QCharts for the studio (chart_builder.h).
locstudio_add_library(plots
  SOURCES
    chart_builder.cpp
    qt_plot_renderer.cpp
  DEPS locstudio::plot Qt6::Charts Qt6::Widgets
  PRIVATE_DEPS Qt6::Svg locstudio::resources)
