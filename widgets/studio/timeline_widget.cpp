#include "widgets/studio/timeline_widget.h"

#include <algorithm>

#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QTimer>
#include <QToolButton>

namespace locstudio {

namespace {
constexpr Timestamp kStepNs = 10'000'000;  // slider resolution: 10 ms
}

TimelineWidget::TimelineWidget(QWidget* parent)
    : QWidget(parent),
      slider_(new QSlider(Qt::Horizontal, this)),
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
  layout->addWidget(slider_, 1);
  layout->addWidget(label_);
  timer_->setInterval(33);
  connect(timer_, &QTimer::timeout, this, &TimelineWidget::advance);
  connect(play_, &QToolButton::toggled, this, &TimelineWidget::setPlaying);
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
  updateLabel();
}

void TimelineWidget::setCursor(Timestamp stamp) {
  stamp = std::clamp(stamp, start_, end_);
  if (stamp == cursor_) return;
  cursor_ = stamp;
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(static_cast<int>((cursor_ - start_) / kStepNs));
  }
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

}  // namespace locstudio
