#include "widgets/studio/plots_panel.h"

#include <algorithm>
#include <cmath>

#include <QChart>
#include <QChartView>
#include <QLegendMarker>
#include <QLineSeries>
#include <QTabWidget>
#include <QValueAxis>
#include <QVBoxLayout>

#include "engine/render/render_scene.h"
#include "widgets/studio/run_job.h"

namespace locstudio {

namespace {

QColor ToQColor(const Rgba& c) { return QColor::fromRgbF(c.r, c.g, c.b, c.a); }

QChartView* MakeView(QWidget* parent) {
  auto* view = new QChartView(new QChart, parent);
  view->setRenderHint(QPainter::Antialiasing, false);  // software-rasterized: keep repaints cheap
  view->chart()->legend()->setAlignment(Qt::AlignTop);
  view->chart()->setMargins(QMargins(2, 2, 2, 2));
  QFont small = view->font();
  small.setPointSizeF(small.pointSizeF() * 0.85);
  view->chart()->legend()->setFont(small);
  return view;
}

void ResetChart(QChart* chart, const QString& title) {
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) {
    chart->removeAxis(a);
    delete a;
  }
  chart->setTitle(QString());  // the tab names the chart; keep the height for the data
  chart->setToolTip(title);
}

QValueAxis* Axis(QChart* chart, const QString& title, Qt::Alignment align, double min, double max) {
  auto* a = new QValueAxis;
  a->setTitleText(title);
  a->setRange(min, max);
  a->setLabelFormat("%.4g");
  QFont f = a->labelsFont();
  f.setPointSizeF(f.pointSizeF() * 0.85);
  a->setLabelsFont(f);
  a->setTitleFont(f);
  chart->addAxis(a, align);
  return a;
}

void Attach(QChart* chart, QLineSeries* s, QValueAxis* x, QValueAxis* y) {
  chart->addSeries(s);
  s->attachAxis(x);
  s->attachAxis(y);
}

QLineSeries* CursorLine(QChart* chart, QValueAxis* x, QValueAxis* y) {
  auto* s = new QLineSeries;
  s->setName(QObject::tr("cursor"));
  s->setPen(QPen(QColor(0x555555), 1.0, Qt::DashLine));
  Attach(chart, s, x, y);
  chart->legend()->markers(s).front()->setVisible(false);
  return s;
}

}  // namespace

PlotsPanel::PlotsPanel(QWidget* parent)
    : QWidget(parent), tabs_(new QTabWidget(this)), error_(MakeView(this)), cdf_(MakeView(this)), health_(MakeView(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  tabs_->addTab(error_, tr("Error over time"));
  tabs_->addTab(cdf_, tr("Error CDF"));
  tabs_->addTab(health_, tr("Health"));
  layout->addWidget(tabs_);
  setRuns({}, 0);
}

int PlotsPanel::seriesCount(int tab) const {
  const QChartView* v = tab == 0 ? error_ : tab == 1 ? cdf_ : health_;
  return static_cast<int>(v->chart()->series().size());
}

void PlotsPanel::setRuns(const std::vector<const RunRecord*>& runs, Timestamp log_start) {
  // Charts are costly to rebuild: only when the runs shown change.
  std::vector<int> key{static_cast<int>(log_start % 1000003)};
  for (const RunRecord* r : runs) key.push_back(r->id);
  if (built_ && key == shown_) return;
  built_ = true;
  shown_ = key;
  start_ = log_start;
  double t_max = 1.0, e_max = 0.0;
  // Error over time and CDF: ATE translation error per associated pose.
  QChart* ec = error_->chart();
  QChart* cc = cdf_->chart();
  ResetChart(ec, tr("Position error vs ground truth"));
  ResetChart(cc, tr("Cumulative distribution of the position error"));
  std::vector<QLineSeries*> err_series, cdf_series;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    if (!r.evaluation) continue;
    const QColor color = ToQColor(PaletteColor(i == 1 ? 3 : i));
    const QString name = QString::fromStdString(r.pipeline) + " #" + QString::number(r.id);
    auto* s = new QLineSeries;
    s->setName(name);
    s->setColor(color);
    const auto& ate = r.evaluation->ate;
    QList<QPointF> pts;
    pts.reserve(static_cast<qsizetype>(ate.stamps.size()));
    for (double e : ate.errors_m) e_max = std::max(e_max, e);
    const std::size_t every = std::max<std::size_t>(1, ate.stamps.size() / 600);
    for (std::size_t k = 0; k < ate.stamps.size(); k += every) {
      const double t = StampToSeconds(ate.stamps[k] - start_);
      pts.append({t, ate.errors_m[k]});
      t_max = std::max(t_max, t);
      e_max = std::max(e_max, ate.errors_m[k]);
    }
    s->replace(pts);
    err_series.push_back(s);
    std::vector<double> sorted = ate.errors_m;
    std::sort(sorted.begin(), sorted.end());
    auto* c = new QLineSeries;
    c->setName(name);
    c->setColor(color);
    QList<QPointF> cpts;
    const std::size_t step = std::max<std::size_t>(1, sorted.size() / 400);
    for (std::size_t k = 0; k < sorted.size(); k += step) {  // at most ~400 points
      cpts.append({sorted[k], static_cast<double>(k + 1) / static_cast<double>(sorted.size())});
    }
    if (!sorted.empty()) cpts.append({sorted.back(), 1.0});
    c->replace(cpts);
    cdf_series.push_back(c);
  }
  error_max_ = e_max > 0 ? e_max * 1.05 : 1.0;
  auto* ex = Axis(ec, tr("time [s]"), Qt::AlignBottom, 0, t_max);
  auto* ey = Axis(ec, tr("error [m]"), Qt::AlignLeft, 0, error_max_);
  for (auto* s : err_series) Attach(ec, s, ex, ey);
  error_cursor_ = CursorLine(ec, ex, ey);
  auto* cx = Axis(cc, tr("error [m]"), Qt::AlignBottom, 0, error_max_);
  auto* cy = Axis(cc, tr("fraction of poses"), Qt::AlignLeft, 0, 1.0);
  for (auto* s : cdf_series) Attach(cc, s, cx, cy);

  // Health of the first run: ESS and particle count (left), scan-match score (right).
  QChart* hc = health_->chart();
  ResetChart(hc, tr("Health"));
  double n_max = 1.0, score_max = 0.0;
  auto* ess = new QLineSeries;
  auto* count = new QLineSeries;
  auto* score = new QLineSeries;
  if (!runs.empty() && runs.front()->result) {
    const RunRecord& r = *runs.front();
    tabs_->setTabText(2, tr("Health: %1 #%2").arg(QString::fromStdString(r.pipeline)).arg(r.id));
    QList<QPointF> e, n, m;
    const auto& diags = r.result->diagnostics;
    const std::size_t every = std::max<std::size_t>(1, diags.size() / 600);
    for (std::size_t k = 0; k < diags.size(); k += every) {
      const StepDiagnostics& d = diags[k];
      const double t = StampToSeconds(d.stamp - start_);
      t_max = std::max(t_max, t);
      if (std::isfinite(d.ess)) { e.append({t, d.ess}); n_max = std::max(n_max, d.ess); }
      if (d.particles >= 0) { n.append({t, static_cast<double>(d.particles)}); n_max = std::max(n_max, static_cast<double>(d.particles)); }
      if (std::isfinite(d.scan_match_score)) { m.append({t, d.scan_match_score}); score_max = std::max(score_max, d.scan_match_score); }
    }
    ess->replace(e);
    count->replace(n);
    score->replace(m);
  }
  ess->setName(tr("ESS"));
  count->setName(tr("particles"));
  score->setName(tr("scan-match score"));
  health_max_ = n_max * 1.05;
  auto* hx = Axis(hc, tr("time [s]"), Qt::AlignBottom, 0, t_max);
  auto* hy = Axis(hc, tr("particles / ESS"), Qt::AlignLeft, 0, health_max_);
  auto* hs = Axis(hc, tr("score"), Qt::AlignRight, 0, score_max > 0 ? score_max * 1.05 : 1.0);
  Attach(hc, ess, hx, hy);
  Attach(hc, count, hx, hy);
  Attach(hc, score, hx, hs);
  health_cursor_ = CursorLine(hc, hx, hy);
  setCursor(cursor_);
}

void PlotsPanel::setCursor(Timestamp stamp) {
  cursor_ = stamp;
  const double t = StampToSeconds(stamp - start_);
  if (error_cursor_) error_cursor_->replace(QList<QPointF>{{t, 0.0}, {t, error_max_}});
  if (health_cursor_) health_cursor_->replace(QList<QPointF>{{t, 0.0}, {t, health_max_}});
}

}  // namespace locstudio
