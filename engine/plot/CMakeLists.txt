# engine/plot: charts as plain data (PlotSpec) and the PlotRenderer interface
# that draws them. No Qt: the Qt Charts renderer lives in widgets/plots and
# is handed in by the front end (app/batch).
locstudio_add_library(plot
  SOURCES
    plot_spec.cpp
    palette.cpp
  DEPS locstudio::core)
