#pragma once
// PlotsPanel: error over time, error CDF and health (ESS, particle count,
// or the scan-match score of a localizer without particles) of the runs on
// display, with a cursor line at the timeline time. The charts are
// PlotSpecs drawn by widgets/plots' BuildChart, the component the batch
// report renders its PNGs with. A run over seeds is its mean error with a
// band of ± one standard deviation.

#include <cstdint>
#include <vector>

#include <QWidget>

#include "engine/core/time.h"

class QChartView;
class QLineSeries;
class QTabWidget;

namespace locstudio {

struct RunRecord;

class PlotsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlotsPanel(QWidget* parent = nullptr);

  // `rgb`: each run's colour (ShownRunColors, the map view's); empty: the
  // run palette in order.
  void setRuns(const std::vector<const RunRecord*>& runs, Timestamp log_start,
               const std::vector<std::uint32_t>& rgb = {});
  void setCursor(Timestamp stamp);
  QTabWidget* tabs() const { return tabs_; }
  int seriesCount(int tab) const;
  int bandCount() const;  // bands (runs over seeds) in the error plot

 private:
  QTabWidget* tabs_;
  QChartView* error_;
  QChartView* cdf_;
  QChartView* health_;
  QLineSeries* error_cursor_ = nullptr;
  QLineSeries* health_cursor_ = nullptr;
  double error_max_ = 1.0;
  double health_max_ = 1.0;
  Timestamp start_ = 0;
  bool built_ = false;
  std::vector<std::int64_t> shown_;  // log start, run ids and colours of the charts as built
  Timestamp cursor_ = 0;
};

}  // namespace locstudio
