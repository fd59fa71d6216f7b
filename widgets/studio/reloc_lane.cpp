#include "widgets/studio/reloc_lane.h"

#include <algorithm>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>

#include "engine/reloc/reloc_attempt.h"

namespace locstudio {

RelocLane::RelocLane(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(12);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  hide();
}

void RelocLane::setRange(Timestamp start, Timestamp end) {
  start_ = start;
  end_ = std::max(start, end);
  update();
}

void RelocLane::setCursor(Timestamp stamp) {
  cursor_ = stamp;
  update();
}

void RelocLane::setAttempts(const std::vector<RelocAttempt>& attempts, const QString& run_name) {
  markers_.clear();
  int accepted = 0;
  for (const RelocAttempt& a : attempts) {
    markers_.push_back({a.stamp, a.accepted});
    accepted += a.accepted ? 1 : 0;
  }
  setToolTip(tr("%1: %2 relocalization attempts, %3 accepted (green), %4 refused (grey); click one to explain it")
                 .arg(run_name)
                 .arg(markers_.size())
                 .arg(accepted)
                 .arg(static_cast<int>(markers_.size()) - accepted));
  setVisible(!markers_.empty());
  update();
}

double RelocLane::xOf(Timestamp t) const {
  if (end_ <= start_) return 0.0;
  return static_cast<double>(t - start_) / static_cast<double>(end_ - start_) * width();
}

int RelocLane::attemptAt(double x) const {
  int best = -1;
  double best_d = 5.0;
  for (std::size_t i = 0; i < markers_.size(); ++i) {
    const double d = std::abs(xOf(markers_[i].stamp) - x);
    if (d <= best_d) best = static_cast<int>(i), best_d = d;
  }
  return best;
}

void RelocLane::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), QColor(40, 40, 40));
  p.setRenderHint(QPainter::Antialiasing);
  const double h = height();
  // Refused first, so an accepted marker on top of a refused one shows.
  for (bool accepted : {false, true}) {
    for (const Marker& m : markers_) {
      if (m.accepted != accepted) continue;
      const double x = xOf(m.stamp);
      QPolygonF diamond;
      diamond << QPointF(x, 1) << QPointF(x + 4, h / 2) << QPointF(x, h - 1) << QPointF(x - 4, h / 2);
      p.setPen(Qt::NoPen);
      p.setBrush(accepted ? QColor(60, 200, 90) : QColor(160, 160, 160));
      p.drawPolygon(diamond);
    }
  }
  p.setPen(QPen(Qt::white, 1.0));
  p.drawLine(QPointF(xOf(cursor_), 0), QPointF(xOf(cursor_), h));
}

void RelocLane::mousePressEvent(QMouseEvent* event) {
  const int i = attemptAt(event->position().x());
  if (i >= 0) emit attemptClicked(i);
  QWidget::mousePressEvent(event);
}

}  // namespace locstudio
