// PlotSpec -> QChart (Qt Charts).

#include "widgets/plots/chart_builder.h"

#include <QtCharts/QAreaSeries>
#include <QtCharts/QBarCategoryAxis>
#include <QtCharts/QBarSeries>
#include <QtCharts/QBarSet>
#include <QtCharts/QChart>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

namespace locstudio::plots {

namespace {

QColor ToQColor(const Color& c) { return QColor(c.r, c.g, c.b); }
QString Q(const std::string& s) { return QString::fromStdString(s); }

// Runs of finite points (a NaN ends a run), thinned to about `max_points`
// by keeping each bucket's first, min, max and last point.
std::vector<QList<QPointF>> Runs(const Series& s, PlotKind kind, int max_points) {
  std::vector<QList<QPointF>> runs(1);
  const std::size_t n = s.x.size();
  const std::size_t bucket =
      n > static_cast<std::size_t>(max_points) ? n / static_cast<std::size_t>(max_points / 4) : 1;
  for (std::size_t i0 = 0; i0 < n; i0 += bucket) {
    const std::size_t i1 = std::min(n, i0 + bucket);
    std::size_t lo = n, hi = n;
    for (std::size_t i = i0; i < i1; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        if (!runs.back().isEmpty()) runs.emplace_back();
        continue;
      }
      if (lo == n || s.y[i] < s.y[lo]) lo = i;
      if (hi == n || s.y[i] > s.y[hi]) hi = i;
      if (bucket == 1 || i == i0 || i + 1 == i1 || i == lo || i == hi) {
        const QPointF p(s.x[i], s.y[i]);
        if (kind == PlotKind::kStep && !runs.back().isEmpty())
          runs.back().append(QPointF(p.x(), runs.back().last().y()));
        runs.back().append(p);
      }
    }
  }
  if (runs.back().isEmpty()) runs.pop_back();
  return runs;
}

void Range(const PlotSpec& spec, double* x0, double* x1, double* y0, double* y1) {
  *x0 = *y0 = std::numeric_limits<double>::infinity();
  *x1 = *y1 = -std::numeric_limits<double>::infinity();
  for (const auto& s : spec.series) {
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (i < s.x.size() && std::isfinite(s.x[i])) *x0 = std::min(*x0, s.x[i]), *x1 = std::max(*x1, s.x[i]);
      if (std::isfinite(s.y[i])) *y0 = std::min(*y0, s.y[i]), *y1 = std::max(*y1, s.y[i]);
    }
  }
  for (const auto& b : spec.bands) {
    for (std::size_t i = 0; i < b.x.size() && i < b.y_low.size() && i < b.y_high.size(); ++i) {
      if (!std::isfinite(b.x[i]) || !std::isfinite(b.y_low[i]) || !std::isfinite(b.y_high[i])) continue;
      *x0 = std::min(*x0, b.x[i]), *x1 = std::max(*x1, b.x[i]);
      *y0 = std::min(*y0, b.y_low[i]), *y1 = std::max(*y1, b.y_high[i]);
    }
  }
  if (!std::isfinite(*x0)) *x0 = 0, *x1 = 1;
  if (!std::isfinite(*y0)) *y0 = 0, *y1 = 1;
  if (spec.y_from_zero) *y0 = std::min(0.0, *y0);
  if (spec.y_max) *y1 = *spec.y_max;
  if (*x1 <= *x0) *x1 = *x0 + 1;
  if (*y1 <= *y0) *y1 = *y0 + (*y0 == 0 ? 1 : std::abs(*y0) * 0.1);
}

QValueAxis* ValueAxis(const std::string& title, double lo, double hi, bool nice) {
  auto* axis = new QValueAxis();
  axis->setTitleText(Q(title));
  axis->setRange(lo, hi);
  if (nice) axis->applyNiceNumbers();
  axis->setLabelFormat("%.4g");
  return axis;
}

void AddBars(const PlotSpec& spec, QChart* chart) {
  auto* bars = new QBarSeries();
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const Series& s = spec.series[k];
    auto* set = new QBarSet(Q(s.name));
    for (double v : s.y) set->append(std::isfinite(v) ? v : 0.0);
    const QColor c = ToQColor(s.color.value_or(PaletteColor(k)));
    set->setColor(c);
    set->setBorderColor(c.darker(130));
    bars->append(set);
  }
  chart->addSeries(bars);
  auto* categories = new QBarCategoryAxis();
  for (const auto& c : spec.categories) categories->append(Q(c));
  categories->setTitleText(Q(AxisTitle(spec.x_label, spec.x_unit)));
  chart->addAxis(categories, Qt::AlignBottom);
  bars->attachAxis(categories);
  double x0, x1, y0, y1;
  Range(spec, &x0, &x1, &y0, &y1);
  QValueAxis* y = ValueAxis(AxisTitle(spec.y_label, spec.y_unit), std::min(0.0, y0), y1 * 1.05, !spec.y_max);
  chart->addAxis(y, Qt::AlignLeft);
  bars->attachAxis(y);
}

// A translucent area between the band's low and high curves (points with
// a non-finite value dropped), every k-th point kept past `max_points`.
void AddBand(const Band& b, const QColor& color, int max_points, QChart* chart, QValueAxis* x, QValueAxis* y) {
  if (b.x.size() != b.y_low.size() || b.x.size() != b.y_high.size()) return;
  const std::size_t step = std::max<std::size_t>(1, b.x.size() / static_cast<std::size_t>(std::max(2, max_points)));
  auto* low = new QLineSeries();
  auto* high = new QLineSeries();
  for (std::size_t i = 0; i < b.x.size(); i += step) {
    if (!std::isfinite(b.x[i]) || !std::isfinite(b.y_low[i]) || !std::isfinite(b.y_high[i])) continue;
    low->append(b.x[i], b.y_low[i]);
    high->append(b.x[i], b.y_high[i]);
  }
  auto* area = new QAreaSeries(high, low);  // takes the curves
  area->setName(Q(b.name));
  QColor fill = color;
  fill.setAlpha(80);
  area->setBrush(fill);
  area->setPen(QPen(Qt::NoPen));
  chart->addSeries(area);
  area->attachAxis(x);
  area->attachAxis(y);
  if (b.name.empty()) {
    for (QLegendMarker* m : chart->legend()->markers(area)) m->setVisible(false);
  }
}

void AddLines(const PlotSpec& spec, QChart* chart) {
  double x0, x1, y0, y1;
  Range(spec, &x0, &x1, &y0, &y1);
  QValueAxis* x = ValueAxis(AxisTitle(spec.x_label, spec.x_unit), x0, x1, true);
  QValueAxis* y =
      ValueAxis(AxisTitle(spec.y_label, spec.y_unit), y0, y1 + (spec.y_max ? 0 : 0.03 * (y1 - y0)), !spec.y_max);
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (std::size_t k = 0; k < spec.bands.size(); ++k) {
    const Band& b = spec.bands[k];
    AddBand(b, ToQColor(b.color.value_or(PaletteColor(k))), spec.max_points_per_series, chart, x, y);
  }
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const Series& s = spec.series[k];
    if (s.x.size() != s.y.size()) continue;
    const QColor color = ToQColor(s.color.value_or(PaletteColor(k)));
    bool first = true;
    for (const auto& run : Runs(s, spec.kind, spec.max_points_per_series)) {
      QXYSeries* series = nullptr;
      if (spec.kind == PlotKind::kScatter) {
        auto* scatter = new QScatterSeries();
        scatter->setMarkerSize(6.0);
        scatter->setBorderColor(color);
        series = scatter;
      } else {
        series = new QLineSeries();
        QPen pen(color);
        pen.setWidthF(1.6);
        series->setPen(pen);
      }
      series->setColor(color);
      series->setName(Q(s.name));
      series->append(run);
      chart->addSeries(series);
      series->attachAxis(x);
      series->attachAxis(y);
      // One legend entry per named series, not per run.
      if (!first || s.name.empty()) {
        for (QLegendMarker* m : chart->legend()->markers(series)) m->setVisible(false);
      }
      first = false;
    }
  }
}

}  // namespace

QChart* BuildChart(const PlotSpec& spec) {
  auto* chart = new QChart();
  chart->setTitle(Q(spec.title));
  QFont title_font = chart->titleFont();
  title_font.setPointSizeF(11.0);
  title_font.setBold(true);
  chart->setTitleFont(title_font);
  chart->setBackgroundRoundness(0);
  chart->setMargins(QMargins(6, 6, 6, 6));
  chart->setAnimationOptions(QChart::NoAnimation);
  if (spec.kind == PlotKind::kBars) {
    AddBars(spec, chart);
  } else {
    AddLines(spec, chart);
  }
  chart->legend()->setVisible(spec.legend && !(spec.series.empty() && spec.bands.empty()));
  chart->legend()->setAlignment(Qt::AlignBottom);
  return chart;
}

}  // namespace locstudio::plots
