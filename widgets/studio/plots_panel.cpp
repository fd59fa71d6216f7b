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
#include "widgets/plots/chart_builder.h"
#include "engine/plot/palette.h"
#include "engine/plot/plot_spec.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/seed_group.h"

namespace locstudio {

namespace {

QChartView* MakeView(QWidget* parent) {
  auto* view = new QChartView(new QChart, parent);
  view->setRenderHint(QPainter::Antialiasing, false);  // software-rasterized: keep repaints cheap
  return view;
}

// Replaces the view's chart with one built from `spec`, compacted for a
// dock (the tab names the chart, so no title). Returns the new chart.
QChart* Show(QChartView* view, const plots::PlotSpec& spec) {
  QChart* old = view->chart();
  QChart* chart = plots::BuildChart(spec);
  chart->setTitle(QString());
  chart->setToolTip(QString::fromStdString(spec.title));
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->legend()->setAlignment(Qt::AlignTop);
  QFont small = view->font();
  small.setPointSizeF(small.pointSizeF() * 0.85);
  chart->legend()->setFont(small);
  for (QAbstractAxis* a : chart->axes()) {
    a->setLabelsFont(small);
    a->setTitleFont(small);
  }
  view->setChart(chart);  // the view owns the new chart and releases the old one
  delete old;
  return chart;
}

// A dashed vertical line on the chart's first axes; returns it and the
// y axis top it spans to.
QLineSeries* CursorLine(QChart* chart, double* y_max) {
  const auto xs = chart->axes(Qt::Horizontal), ys = chart->axes(Qt::Vertical);
  auto* x = xs.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(xs.front());
  auto* y = ys.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(ys.front());
  if (x == nullptr || y == nullptr) return nullptr;
  auto* s = new QLineSeries;
  s->setName(QObject::tr("cursor"));
  s->setPen(QPen(QColor(0x555555), 1.0, Qt::DashLine));
  chart->addSeries(s);
  s->attachAxis(x);
  s->attachAxis(y);
  if (const auto markers = chart->legend()->markers(s); !markers.isEmpty()) markers.front()->setVisible(false);
  *y_max = y->max();
  return s;
}

plots::PlotSpec Spec(plots::PlotKind kind, std::string title, std::string x_label, std::string x_unit,
                     std::string y_label, std::string y_unit) {
  plots::PlotSpec spec;
  spec.kind = kind;
  spec.title = std::move(title);
  spec.x_label = std::move(x_label);
  spec.x_unit = std::move(x_unit);
  spec.y_label = std::move(y_label);
  spec.y_unit = std::move(y_unit);
  spec.y_from_zero = true;
  spec.max_points_per_series = 1200;
  return spec;
}

// A run over seeds: the mean error over time with a band of ± one standard
// deviation (clamped at 0), and the CDF of every seed's errors pooled.
// False when the seeds have no common stamps (no evaluation).
bool AddSeedGroup(const RunRecord& r, Timestamp start, plots::Color color, plots::PlotSpec* error,
                  plots::PlotSpec* cdf) {
  const ErrorBand band = SeedErrorBand(r, start);
  if (band.t_s.empty()) return false;
  const std::string n = std::to_string(r.seed_runs.size());
  const std::string name = r.pipeline + " #" + std::to_string(r.id);
  plots::Band b{"", band.t_s, {}, {}, color};  // no legend entry of its own: the mean's names both
  for (std::size_t i = 0; i < band.t_s.size(); ++i) {
    b.y_low.push_back(std::max(0.0, band.mean_m[i] - band.std_m[i]));
    b.y_high.push_back(band.mean_m[i] + band.std_m[i]);
  }
  error->series.push_back({name + " mean ± sd", band.t_s, band.mean_m, color});
  error->bands.push_back(std::move(b));
  std::vector<double> pooled;
  for (const auto& s : r.seed_runs) {
    const auto& e = s->evaluation->ate.errors_m;
    pooled.insert(pooled.end(), e.begin(), e.end());
  }
  plots::Series c = plots::CdfSeries(name + " (" + n + " seeds)", pooled);
  c.color = color;
  cdf->series.push_back(std::move(c));
  return true;
}

}  // namespace

PlotsPanel::PlotsPanel(QWidget* parent)
    : QWidget(parent),
      tabs_(new QTabWidget(this)),
      error_(MakeView(this)),
      cdf_(MakeView(this)),
      health_(MakeView(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  tabs_->addTab(error_, tr("Error over time"));
  tabs_->addTab(cdf_, tr("Error CDF"));
  tabs_->addTab(health_, tr("Health"));
  layout->addWidget(tabs_);
  setRuns({}, 0);
}

int PlotsPanel::bandCount() const {
  int n = 0;
  for (QAbstractSeries* s : error_->chart()->series()) n += s->type() == QAbstractSeries::SeriesTypeArea ? 1 : 0;
  return n;
}

int PlotsPanel::seriesCount(int tab) const {
  const QChartView* v = tab == 0 ? error_ : tab == 1 ? cdf_ : health_;
  return static_cast<int>(v->chart()->series().size());
}

void PlotsPanel::setRuns(const std::vector<const RunRecord*>& runs, Timestamp log_start,
                         const std::vector<std::uint32_t>& rgb) {
  // Charts are costly to rebuild: only when the runs shown (or their colours) change.
  std::vector<std::int64_t> key{log_start};
  for (const RunRecord* r : runs) key.push_back(r->id);
  for (std::uint32_t c : rgb) key.push_back(c);
  const auto RunColor = [&](std::size_t i) { return plots::Color::Hex(i < rgb.size() ? rgb[i] : RunRgb(i)); };
  if (built_ && key == shown_) return;
  built_ = true;
  shown_ = key;
  start_ = log_start;

  // Error over time and its CDF: the ATE translation error per pose.
  plots::PlotSpec error = Spec(plots::PlotKind::kLine, "Position error vs ground truth", "time", "s", "error", "m");
  plots::PlotSpec cdf = Spec(plots::PlotKind::kStep, "Cumulative distribution of the position error", "error", "m",
                             "fraction of poses", "");
  cdf.y_max = 1.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    if (!r.evaluation) continue;
    if (r.isSeedGroup() && AddSeedGroup(r, start_, RunColor(i), &error, &cdf)) continue;
    const std::string name = r.pipeline + " #" + std::to_string(r.id);
    const auto& ate = r.evaluation->ate;
    plots::Series s{name, {}, ate.errors_m, RunColor(i)};
    s.x.reserve(ate.stamps.size());
    for (Timestamp t : ate.stamps) s.x.push_back(StampToSeconds(t - start_));
    error.series.push_back(std::move(s));
    plots::Series c = plots::CdfSeries(name, ate.errors_m);
    c.color = RunColor(i);
    cdf.series.push_back(std::move(c));
  }
  error_cursor_ = CursorLine(Show(error_, error), &error_max_);
  Show(cdf_, cdf);

  // Health of the first run: ESS, the particles it is taken over (weighed
  // before resampling) and the particles kept after it, for a particle
  // filter; else the scan-match score. AMCL's KLD resampling keeps fewer
  // particles than it weighed, so the ESS can exceed the kept count.
  plots::PlotSpec health = Spec(plots::PlotKind::kLine, "Health", "time", "s", "particles / ESS", "");
  if (!runs.empty() && runs.front()->result) {
    const RunRecord& r = *runs.front();
    tabs_->setTabText(2, tr("Health: %1 #%2").arg(QString::fromStdString(r.pipeline)).arg(r.id));
    plots::Series ess{"ESS", {}, {}, plots::PaletteColor(0)}, count{"particles", {}, {}, plots::PaletteColor(1)},
        score{"scan-match score", {}, {}, plots::PaletteColor(2)},
        weighed{"particles weighed", {}, {}, plots::PaletteColor(3)};
    count.name = "particles kept";
    for (const StepDiagnostics& d : r.result->diagnostics) {
      const double t = StampToSeconds(d.stamp - start_);
      if (std::isfinite(d.ess)) ess.x.push_back(t), ess.y.push_back(d.ess);
      if (d.particles >= 0) count.x.push_back(t), count.y.push_back(static_cast<double>(d.particles));
      if (d.weighed >= 0) weighed.x.push_back(t), weighed.y.push_back(static_cast<double>(d.weighed));
      if (std::isfinite(d.scan_match_score)) score.x.push_back(t), score.y.push_back(d.scan_match_score);
    }
    if (!count.y.empty()) {
      if (!ess.y.empty()) health.series.push_back(std::move(ess));
      if (!weighed.y.empty()) health.series.push_back(std::move(weighed));
      health.series.push_back(std::move(count));
    } else if (!score.y.empty()) {
      health.y_label = "scan-match score";
      health.series.push_back(std::move(score));
    }
  }
  health_cursor_ = CursorLine(Show(health_, health), &health_max_);
  setCursor(cursor_);
}

void PlotsPanel::setCursor(Timestamp stamp) {
  cursor_ = stamp;
  const double t = StampToSeconds(stamp - start_);
  if (error_cursor_) error_cursor_->replace(QList<QPointF>{{t, 0.0}, {t, error_max_}});
  if (health_cursor_) health_cursor_->replace(QList<QPointF>{{t, 0.0}, {t, health_max_}});
}

}  // namespace locstudio
