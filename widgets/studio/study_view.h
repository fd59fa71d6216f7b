#pragma once
// StudyView: a parameter study's folder (engine/study) in the studio: the
// Pareto plot of its points (the first objective against the second, each
// point's mean over its runs; the front in red) and a table of the front.
// Clicking a point (in the plot or the table) emits pointChosen with it: the
// main window loads its values into the parameter panel and re-runs that
// pipeline live (StudioWindow::applyStudyPoint). A non-modal dialog, opened
// by File > Open study….

#include <memory>
#include <vector>

#include <QDialog>
#include <QPointF>
#include <QString>

#include "engine/study/study_analysis.h"

class QLabel;
class QTableWidget;
class QChartView;
class QScatterSeries;

namespace locstudio {

class LocalizerRegistry;

class StudyView : public QDialog {
  Q_OBJECT

 public:
  explicit StudyView(QWidget* parent = nullptr);
  // Reads the study folder (its manifest's study file, its rows); returns
  // the error shown when it cannot.
  QString open(const QString& dir, const LocalizerRegistry& registry);

  const Study& study() const { return study_; }
  const std::vector<PointSummary>& points() const { return points_; }
  const std::vector<std::size_t>& front() const { return front_; }
  // The summary plotted nearest `value` (chart coordinates), or -1.
  int pointAt(const QPointF& value) const;
  // As a click on summary `index`.
  void choosePoint(int index);
  QChartView* chart() const { return chart_; }

 signals:
  void pointChosen(const locstudio::PointSummary& point);

 private:
  void buildChart();
  void fillFront();
  Study study_;
  std::vector<PointSummary> points_;
  std::vector<std::size_t> front_;
  std::vector<int> plotted_;  // summary index of each plotted point, in plot order
  std::vector<QPointF> coords_;
  QLabel* title_;
  QChartView* chart_;
  QTableWidget* table_;
  QLabel* chosen_;
};

}  // namespace locstudio
