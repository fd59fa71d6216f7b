#include "widgets/studio/timeline_widget.h"

#include <algorithm>
#include <cmath>

#include "engine/pipeline/localizer.h"
#include "engine/pipeline/runner.h"
#include "widgets/studio/consensus_lane.h"
#include "widgets/studio/reloc_lane.h"

#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>
#include <QSlider>
#include <QTimer>
#include <QToolButton>

namespace locstudio {

namespace {
constexpr Timestamp kStepNs = 10'000'000;  // slider resolution: 10 ms
constexpr int kSlimHeight = 40;            // slider and health lane
constexpr int kConsensusHeight = 46;       // added while the consensus lane shows
constexpr int kRelocHeight = 14;           // added while the relocalization lane shows
}  // namespace

TimelineWidget::TimelineWidget(QWidget* parent)
    : QWidget(parent),
      slider_(new QSlider(Qt::Horizontal, this)),
      lane_(new HealthLane(this)),
      consensus_(new ConsensusLane(this)),
      reloc_(new RelocLane(this)),
      label_(new QLabel(this)),
      play_(new QToolButton(this)),
      speed_(new QComboBox(this)),
      timer_(new QTimer(this)) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 2, 6, 2);
  play_->setCheckable(true);
  play_->setText("▶");
  play_->setToolTip(tr("Play / pause"));
  for (const char* s : {"0.25×", "0.5×", "1×", "2×", "5×", "10×"}) speed_->addItem(s);
  speed_->setCurrentIndex(2);
  label_->setMinimumWidth(150);
  layout->addWidget(play_);
  layout->addWidget(speed_);
  auto* middle = new QVBoxLayout();
  middle->setSpacing(1);
  middle->addWidget(slider_);
  middle->addWidget(lane_);
  middle->addWidget(reloc_);
  middle->addWidget(consensus_);
  layout->addLayout(middle, 1);
  setMaximumHeight(kSlimHeight);
  layout->addWidget(label_);
  timer_->setInterval(33);
  connect(timer_, &QTimer::timeout, this, &TimelineWidget::advance);
  connect(play_, &QToolButton::toggled, this, &TimelineWidget::setPlaying);
  connect(reloc_, &RelocLane::attemptClicked, this, &TimelineWidget::relocAttemptClicked);
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    const Timestamp t = start_ + static_cast<Timestamp>(v) * kStepNs;
    if (std::llabs(t - cursor_) >= kStepNs) setCursor(t);
  });
  updateLabel();
}

void TimelineWidget::setRange(Timestamp start, Timestamp end) {
  start_ = start;
  end_ = std::max(start, end);
  const QSignalBlocker block(slider_);
  slider_->setRange(0, static_cast<int>((end_ - start_) / kStepNs));
  cursor_ = std::clamp(cursor_, start_, end_);
  slider_->setValue(static_cast<int>((cursor_ - start_) / kStepNs));
  lane_->setRange(start_, end_);
  consensus_->setRange(start_, end_);
  reloc_->setRange(start_, end_);
  updateLabel();
}

void TimelineWidget::setConsensusRun(const RunResult* run, const Trajectory& ground_truth, const QString& run_name) {
  consensus_->setRun(run, ground_truth, run_name);
  consensus_->setCursor(cursor_);
  updateHeight();
}

void TimelineWidget::setRelocRun(const RunResult* run, const QString& run_name) {
  static const std::vector<RelocAttempt> kNone;
  reloc_->setAttempts(run != nullptr ? run->relocalizations : kNone, run_name);
  reloc_->setCursor(cursor_);
  updateHeight();
}

void TimelineWidget::updateHeight() {
  setMaximumHeight(kSlimHeight + (consensus_->isVisibleTo(this) ? kConsensusHeight : 0) +
                   (reloc_->isVisibleTo(this) ? kRelocHeight : 0));
}

void TimelineWidget::setCursor(Timestamp stamp) {
  stamp = std::clamp(stamp, start_, end_);
  if (stamp == cursor_) return;
  cursor_ = stamp;
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(static_cast<int>((cursor_ - start_) / kStepNs));
  }
  lane_->setCursor(cursor_);
  consensus_->setCursor(cursor_);
  reloc_->setCursor(cursor_);
  updateLabel();
  emit cursorChanged(cursor_);
}

bool TimelineWidget::isPlaying() const { return timer_->isActive(); }

void TimelineWidget::setPlaying(bool on) {
  {
    const QSignalBlocker block(play_);
    play_->setChecked(on);
  }
  play_->setText(on ? "❚❚" : "▶");
  if (on) {
    if (cursor_ >= end_) setCursor(start_);
    last_tick_ms_ = QDateTime::currentMSecsSinceEpoch();
    timer_->start();
  } else {
    timer_->stop();
  }
}

void TimelineWidget::setSpeed(double factor) {
  const QString text = QString::number(factor) + "×";
  const int i = speed_->findText(text);
  if (i >= 0) speed_->setCurrentIndex(i);
}

void TimelineWidget::advance() {
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  const double factor = speed_->currentText().chopped(1).toDouble();
  const auto dt = static_cast<Timestamp>(static_cast<double>(now - last_tick_ms_) * 1e6 * factor);
  last_tick_ms_ = now;
  setCursor(cursor_ + dt);
  if (cursor_ >= end_) setPlaying(false);
}

void TimelineWidget::updateLabel() {
  label_->setText(
      QString::fromStdString(FormatSeconds(cursor_ - start_, 2) + " / " + FormatSeconds(end_ - start_, 2) + " s"));
}

HealthLane::HealthLane(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(10);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setToolTip(tr("Health of the run: tracking failed (red), lost (orange), EKF NIS (line)"));
}

void HealthLane::setRange(Timestamp start, Timestamp end) {
  start_ = start;
  end_ = std::max(start, end);
  update();
}

void HealthLane::setCursor(Timestamp stamp) {
  cursor_ = stamp;
  update();
}

void HealthLane::setHealth(const std::vector<StepDiagnostics>& diagnostics, const QString& run_name, double nis_bound) {
  failed_.clear();
  lost_.clear();
  nis_.clear();
  nis_bound_ = nis_bound;
  // Consecutive flagged steps form one span, from the first flagged step to
  // the next step (the motion is unknown until a step succeeds again).
  auto spans = [&](auto flagged, std::vector<Span>* out) {
    for (std::size_t i = 0; i < diagnostics.size(); ++i) {
      if (!flagged(diagnostics[i])) continue;
      std::size_t j = i;
      while (j + 1 < diagnostics.size() && flagged(diagnostics[j + 1])) ++j;
      const Timestamp to = j + 1 < diagnostics.size() ? diagnostics[j + 1].stamp : diagnostics[j].stamp;
      out->push_back({diagnostics[i].stamp, to});
      i = j;
    }
  };
  spans([](const StepDiagnostics& d) { return d.tracking_failed; }, &failed_);
  spans([](const StepDiagnostics& d) { return d.lost; }, &lost_);
  std::vector<double> values;
  for (const StepDiagnostics& d : diagnostics) {
    if (std::isfinite(d.nis)) nis_.push_back({d.stamp, d.nis}), values.push_back(d.nis);
  }
  // The lane's top: the 95th percentile (or the bound, if higher), so one
  // outlier does not flatten the rest.
  nis_top_ = std::max(1e-9, nis_bound);
  if (!values.empty()) {
    const std::size_t k = (values.size() - 1) * 95 / 100;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    nis_top_ = std::max(nis_top_, 1.2 * values[k]);
  }
  setToolTip(run_name.isEmpty() ? tr("No run")
                                : tr("%1: %2 tracking failures, %3 lost stretches%4")
                                      .arg(run_name)
                                      .arg(failed_.size())
                                      .arg(lost_.size())
                                      .arg(nis_.empty() ? QString() : tr(", NIS of %1 updates").arg(nis_.size())));
  update();
}

double HealthLane::XOf(Timestamp t) const {
  if (end_ <= start_) return 0.0;
  return static_cast<double>(t - start_) / static_cast<double>(end_ - start_) * width();
}

void HealthLane::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), QColor(40, 40, 40));
  const int h = height();
  for (const Span& s : lost_)
    p.fillRect(QRectF(XOf(s.first), 0, std::max(1.0, XOf(s.second) - XOf(s.first)), h), QColor(230, 140, 30));
  for (const Span& s : failed_)
    p.fillRect(QRectF(XOf(s.first), 0, std::max(1.0, XOf(s.second) - XOf(s.first)), h), QColor(220, 50, 50));
  if (!nis_.empty()) {
    p.setRenderHint(QPainter::Antialiasing);
    auto y_of = [&](double v) { return h - 1.0 - std::min(1.0, v / nis_top_) * (h - 2.0); };
    if (nis_bound_ > 0.0) {
      p.setPen(QPen(QColor(150, 150, 150), 1.0, Qt::DashLine));
      p.drawLine(QPointF(0, y_of(nis_bound_)), QPointF(width(), y_of(nis_bound_)));
    }
    QPolygonF line;
    line.reserve(static_cast<int>(nis_.size()));
    for (const auto& [t, v] : nis_) line << QPointF(XOf(t), y_of(v));
    p.setPen(QPen(QColor(90, 200, 255), 1.0));
    p.drawPolyline(line);
  }
  p.setPen(QPen(Qt::white, 1.0));
  p.drawLine(QPointF(XOf(cursor_), 0), QPointF(XOf(cursor_), h));
}

}  // namespace locstudio
