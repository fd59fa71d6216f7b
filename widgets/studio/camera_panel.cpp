#include "widgets/studio/camera_panel.h"

#include <QImage>
#include <QPixmap>

#include "engine/sensors/sensor_log.h"

namespace locstudio {

CameraPanel::CameraPanel(QWidget* parent) : QLabel(parent) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(160, 120);
  setStyleSheet("background: #2b2b2b; color: #bbbbbb");
  setLog(nullptr);
}

void CameraPanel::setLog(const SensorLog* log) {
  log_ = log;
  shown_ = -1;
  shows_image_ = false;
  setPixmap({});
  setText(log_ && log_->has_camera ? tr("camera: move the timeline") : tr("No camera in this log"));
}

void CameraPanel::setCursor(Timestamp stamp) {
  if (!log_ || !log_->has_camera) return;
  // The last RGB-D frame at or before the cursor.
  std::size_t i = log_->Seek(stamp + 1);
  const RgbdFrame* frame = nullptr;
  while (i > 0 && frame == nullptr) frame = std::get_if<RgbdFrame>(&(*log_)[--i]);
  if (frame == nullptr || frame->stamp == shown_) return;
  shown_ = frame->stamp;
  auto rgb = frame->Rgb();
  if (!rgb.ok() || (*rgb)->type != PixelType::kU8 || ((*rgb)->channels != 3 && (*rgb)->channels != 1)) {
    shows_image_ = false;
    setPixmap({});
    setText(rgb.ok() ? tr("unsupported image format") : QString::fromStdString(rgb.status().message()));
    return;
  }
  const Image& im = **rgb;
  const QImage view(im.data.data(), im.width, im.height, im.width * im.channels,
                    im.channels == 3 ? QImage::Format_RGB888 : QImage::Format_Grayscale8);
  setPixmap(QPixmap::fromImage(view.scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation)));
  shows_image_ = true;
}

}  // namespace locstudio
