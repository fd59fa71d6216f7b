#pragma once
// TimelineWidget: a scrubber over the log's time with play/pause and a
// speed choice. One cursor time (ns) that the map, camera and plots follow.

#include <QWidget>

#include "engine/core/time.h"

class QSlider;
class QLabel;
class QToolButton;
class QComboBox;
class QTimer;

namespace locstudio {

class TimelineWidget : public QWidget {
  Q_OBJECT

 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setRange(Timestamp start, Timestamp end);
  void setCursor(Timestamp stamp);
  Timestamp cursor() const { return cursor_; }
  bool isPlaying() const;
  void setPlaying(bool on);
  void setSpeed(double factor);

 signals:
  void cursorChanged(long long stamp);

 private:
  void advance();
  void updateLabel();
  QSlider* slider_;
  QLabel* label_;
  QToolButton* play_;
  QComboBox* speed_;
  QTimer* timer_;
  Timestamp start_ = 0;
  Timestamp end_ = 0;
  Timestamp cursor_ = 0;
  qint64 last_tick_ms_ = 0;
};

}  // namespace locstudio
