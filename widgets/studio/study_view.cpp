#include "widgets/studio/study_view.h"

#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QLabel>
#include <QScatterSeries>
#include <QTableWidget>
#include <QValueAxis>
#include <QVBoxLayout>

#include <cmath>
#include <limits>

#include "engine/study/study_merge.h"
#include "engine/study/study_runner.h"

namespace locstudio {

namespace {

QString ParamsText(const PointSummary& p) {
  QStringList parts;
  for (const auto& [name, value] : p.params)
    parts << QStringLiteral("%1 = %2").arg(QString::fromStdString(name), QString::fromStdString(value));
  return parts.join(", ");
}

// The plotted metrics: the first two objectives, else the first metric
// against the point's index.
std::pair<std::string, std::string> Axes(const Study& s) {
  if (s.objectives.size() >= 2) return {s.objectives[1].metric, s.objectives[0].metric};
  const std::string y = !s.objectives.empty() ? s.objectives[0].metric : s.metrics.front();
  return {"", y};
}

}  // namespace

StudyView::StudyView(QWidget* parent)
    : QDialog(parent),
      title_(new QLabel(this)),
      chart_(new QChartView(this)),
      table_(new QTableWidget(this)),
      chosen_(new QLabel(this)) {
  setWindowTitle(tr("Study"));
  setModal(false);
  auto* layout = new QVBoxLayout(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(360);
  layout->addWidget(chart_, 2);
  layout->addWidget(new QLabel(tr("The Pareto front (click a row or a point to load it and run it):"), this));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_, 1);
  chosen_->setWordWrap(true);
  layout->addWidget(chosen_);
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (row >= 0 && row < static_cast<int>(front_.size()))
      choosePoint(static_cast<int>(front_[static_cast<std::size_t>(row)]));
  });
  resize(900, 720);
}

QString StudyView::open(const QString& dir, const LocalizerRegistry& registry) {
  auto file = StudyFileOf(dir.toStdString());
  if (!file.ok()) return QString::fromStdString(file.status().message());
  auto study = LoadStudy(*file, registry);
  if (!study.ok()) return QString::fromStdString(study.status().message());
  auto rows = ReadStudyRows(dir.toStdString());
  if (!rows.ok()) return QString::fromStdString(rows.status().message());
  if (rows->empty()) return tr("%1: no study rows yet").arg(dir);
  study_ = *study;
  SortStudyRows(study_, *rows);
  points_ = SummarizePoints(study_, *rows);
  front_ = ParetoFront(points_, study_.objectives);
  title_->setText(tr("Study %1: %2 runs, %3 points, %4 on the front (%5)")
                      .arg(QString::fromStdString(study_.name))
                      .arg(rows->size())
                      .arg(points_.size())
                      .arg(front_.size())
                      .arg(dir));
  setWindowTitle(tr("Study %1").arg(QString::fromStdString(study_.name)));
  buildChart();
  fillFront();
  chosen_->clear();
  return {};
}

void StudyView::buildChart() {
  auto* chart = new QChart();
  const auto [x_metric, y_metric] = Axes(study_);
  auto* all = new QScatterSeries(chart);
  all->setName(tr("points (mean over runs)"));
  all->setColor(QColor(0x9a, 0x9a, 0x9a));
  all->setMarkerSize(9);
  auto* best = new QScatterSeries(chart);
  best->setName(tr("Pareto front"));
  best->setColor(QColor(0xd6, 0x27, 0x28));
  best->setMarkerSize(12);
  auto* beyond = new QScatterSeries(chart);  // far past the front (lost tracks): at the axis' edge
  beyond->setColor(QColor(0xff, 0x9f, 0x40));
  beyond->setMarkerSize(9);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double cap_x = x_metric.empty() ? kInf : FrontAxisEnd(points_, front_, x_metric);
  const double cap_y = FrontAxisEnd(points_, front_, y_metric);
  double worst = -kInf;
  plotted_.clear(), coords_.clear();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    double x = x_metric.empty() ? static_cast<double>(points_[i].point) : points_[i].Mean(x_metric);
    double y = points_[i].Mean(y_metric);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const bool on_front = std::find(front_.begin(), front_.end(), i) != front_.end();
    const bool out = x > cap_x || y > cap_y;
    if (out) worst = std::max(worst, y > cap_y ? y : x);
    x = std::min(x, cap_x), y = std::min(y, cap_y);
    (on_front ? best : out ? beyond : all)->append(x, y);
    plotted_.push_back(static_cast<int>(i));
    coords_.emplace_back(x, y);
  }
  beyond->setName(tr("%1 beyond the axis (up to %2), at its edge").arg(beyond->count()).arg(worst, 0, 'g', 3));
  chart->addSeries(all);
  if (beyond->count() > 0) {
    chart->addSeries(beyond);
  } else {
    delete beyond;
    beyond = nullptr;
  }
  chart->addSeries(best);
  chart->createDefaultAxes();
  const auto axes_x = chart->axes(Qt::Horizontal), axes_y = chart->axes(Qt::Vertical);
  // Margins around the points, so that none sits on an axis.
  const auto pad = [&](const QList<QAbstractAxis*>& axes, bool horizontal) {
    if (axes.isEmpty() || coords_.empty()) return;
    auto* axis = qobject_cast<QValueAxis*>(axes.front());
    if (axis == nullptr) return;
    double lo = INFINITY, hi = -INFINITY;
    for (const QPointF& c : coords_) {
      const double v = horizontal ? c.x() : c.y();
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    const double m = hi > lo ? 0.08 * (hi - lo) : std::max(1e-3, 0.1 * std::abs(hi));
    axis->setRange(lo >= 0.0 ? std::max(0.0, lo - m) : lo - m, hi + m);  // errors and costs are never negative
  };
  pad(axes_x, true);
  pad(axes_y, false);
  if (!axes_x.isEmpty()) axes_x.front()->setTitleText(QString::fromStdString(x_metric.empty() ? "point" : x_metric));
  if (!axes_y.isEmpty()) axes_y.front()->setTitleText(QString::fromStdString(y_metric));
  chart->setTitle(
      tr("%1 against %2")
          .arg(QString::fromStdString(y_metric), QString::fromStdString(x_metric.empty() ? "point" : x_metric)));
  for (QScatterSeries* s : {all, beyond, best}) {
    if (s == nullptr) continue;
    connect(s, &QScatterSeries::clicked, this, [this](const QPointF& p) { choosePoint(pointAt(p)); });
  }
  QChart* old = chart_->chart();
  chart_->setChart(chart);
  delete old;
}

void StudyView::fillFront() {
  QStringList headers = {tr("point"), tr("pipeline")};
  for (const StudyObjective& o : study_.objectives) {
    headers << QStringLiteral("%1 %2").arg(o.minimize ? "min" : "max", QString::fromStdString(o.metric));
  }
  headers << tr("parameters");
  table_->clear();
  table_->setColumnCount(static_cast<int>(headers.size()));
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(front_.size()));
  for (std::size_t r = 0; r < front_.size(); ++r) {
    const PointSummary& p = points_[front_[r]];
    int c = 0;
    const auto put = [&](const QString& text) {
      table_->setItem(static_cast<int>(r), c++, new QTableWidgetItem(text));
    };
    put(QString::number(p.point));
    put(QString::fromStdString(p.pipeline));
    for (const StudyObjective& o : study_.objectives) put(QString::number(p.Mean(o.metric), 'g', 4));
    put(ParamsText(p));
  }
  table_->resizeColumnsToContents();
}

int StudyView::pointAt(const QPointF& value) const {
  // Nearest in the plot's own scale: each axis by its span.
  double span_x = 0, span_y = 0;
  for (const QPointF& c : coords_) {
    span_x = std::max(span_x, std::abs(c.x() - coords_.front().x()));
    span_y = std::max(span_y, std::abs(c.y() - coords_.front().y()));
  }
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < coords_.size(); ++i) {
    const double dx = (coords_[i].x() - value.x()) / (span_x > 0 ? span_x : 1.0);
    const double dy = (coords_[i].y() - value.y()) / (span_y > 0 ? span_y : 1.0);
    if (dx * dx + dy * dy < best_d) best_d = dx * dx + dy * dy, best = plotted_[i];
  }
  return best;
}

void StudyView::choosePoint(int index) {
  if (index < 0 || index >= static_cast<int>(points_.size())) return;
  const PointSummary& p = points_[static_cast<std::size_t>(index)];
  chosen_->setText(
      tr("Loaded point %1 (%2): %3 — running it").arg(p.point).arg(QString::fromStdString(p.pipeline), ParamsText(p)));
  emit pointChosen(p);
}

}  // namespace locstudio
