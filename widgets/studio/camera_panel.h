#pragma once
// CameraPanel: the colour image of the RGB-D frame nearest the timeline
// cursor, or a placeholder when the log has no camera.

#include <QLabel>

#include "engine/core/time.h"

namespace locstudio {

class SensorLog;

class CameraPanel : public QLabel {
  Q_OBJECT

 public:
  explicit CameraPanel(QWidget* parent = nullptr);
  void setLog(const SensorLog* log);
  void setCursor(Timestamp stamp);
  bool showsImage() const { return shows_image_; }
  // The stamp of the RGB-D frame on display, -1 when none.
  Timestamp shownStamp() const { return shows_image_ ? shown_ : -1; }

 private:
  const SensorLog* log_ = nullptr;
  Timestamp shown_ = -1;
  bool shows_image_ = false;
};

}  // namespace locstudio
