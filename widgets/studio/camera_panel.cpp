#include "widgets/studio/camera_panel.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <QImage>
#include <QPainter>
#include <QPixmap>
#include <QStringList>

#include "engine/pipeline/runner.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

namespace {

// The step of `run` at exactly `stamp` (features and diagnostics are kept
// in stamp order, one per frame).
template <typename T>
const T* AtStamp(const std::vector<T>& items, Timestamp stamp) {
  const auto it =
      std::lower_bound(items.begin(), items.end(), stamp, [](const T& x, Timestamp t) { return x.stamp < t; });
  return it != items.end() && it->stamp == stamp ? &*it : nullptr;
}

// The first item stamped at or after `stamp`; null when none.
template <typename T>
const T* FirstAtOrAfter(const std::vector<T>& items, Timestamp stamp) {
  const auto it =
      std::lower_bound(items.begin(), items.end(), stamp, [](const T& x, Timestamp t) { return x.stamp < t; });
  return it != items.end() ? &*it : nullptr;
}

// The last item stamped at or before `stamp`; null when none.
template <typename T>
const T* LastAtOrBefore(const std::vector<T>& items, Timestamp stamp) {
  const auto it =
      std::upper_bound(items.begin(), items.end(), stamp, [](Timestamp t, const T& x) { return t < x.stamp; });
  return it != items.begin() ? &*std::prev(it) : nullptr;
}

QColor MarkColor(FeatureMark::State s) {
  switch (s) {
    case FeatureMark::State::kInlier: return QColor(60, 220, 90);
    case FeatureMark::State::kMatched: return QColor(240, 200, 40);
    case FeatureMark::State::kDetected: break;
  }
  return QColor(170, 170, 170);
}

// Optical-flow tracks (Algorithm 1 of the VACF paper): a cyan arrow from
// each corner along its motion since the previous frame.
void DrawFlow(const FrameFeatures& f, double sx, double sy, QPainter* p) {
  p->setPen(QPen(QColor(40, 210, 230), 1.6));
  for (const FlowMark& m : f.flow) {
    const QPointF a(static_cast<double>(m.u) * sx, static_cast<double>(m.v) * sy);
    const QPointF d(static_cast<double>(m.du) * sx, static_cast<double>(m.dv) * sy);
    const QPointF b = a + d;
    p->drawLine(a, b);
    const double len = std::hypot(d.x(), d.y());
    if (len < 2.0) continue;
    // The head: two strokes 5 px long at +-25 degrees off the shaft.
    const QPointF u = d / len, n(-u.y(), u.x());
    const double head = std::min(5.0, 0.5 * len);
    p->drawLine(b, b - head * (0.906 * u + 0.423 * n));
    p->drawLine(b, b - head * (0.906 * u - 0.423 * n));
  }
}

// People boxes (Algorithm 2): magenta rectangles with their score.
void DrawDetections(const FrameFeatures& f, double sx, double sy, QPainter* p) {
  QFont font = p->font();
  font.setPixelSize(11);
  p->setFont(font);
  for (const DetectionMark& d : f.detections) {
    const QRectF box(static_cast<double>(d.x) * sx, static_cast<double>(d.y) * sy, static_cast<double>(d.w) * sx,
                     static_cast<double>(d.h) * sy);
    p->setPen(QPen(QColor(240, 70, 200), 2.0));
    p->setBrush(Qt::NoBrush);
    p->drawRect(box);
    const QString score = QString::number(static_cast<double>(d.score), 'f', 2);
    const QRectF label(box.left(), std::max(0.0, box.top() - 14.0), 6.0 + 7.0 * score.size(), 14.0);
    p->fillRect(label, QColor(240, 70, 200));
    p->setPen(Qt::white);
    p->drawText(label, Qt::AlignCenter, score);
  }
}

void DrawFeatures(const FrameFeatures& f, QImage* image) {
  QPainter p(image);
  p.setRenderHint(QPainter::Antialiasing);
  const double sx = f.width > 0 ? static_cast<double>(image->width()) / f.width : 1.0;
  const double sy = f.height > 0 ? static_cast<double>(image->height()) / f.height : 1.0;
  const double r = std::max(2.0, 3.0 * sx);
  for (const FeatureMark& m : f.marks) {
    const QColor c = MarkColor(m.state);
    const QPointF at(static_cast<double>(m.u) * sx, static_cast<double>(m.v) * sy);
    if (m.state != FeatureMark::State::kDetected && std::isfinite(m.ref_u) && std::isfinite(m.ref_v)) {
      p.setPen(QPen(c, 1.0));
      p.drawLine(at, QPointF(static_cast<double>(m.ref_u) * sx, static_cast<double>(m.ref_v) * sy));
    }
    p.setPen(QPen(c, m.state == FeatureMark::State::kInlier ? 1.6 : 1.0));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(at, r, r);
  }
  DrawFlow(f, sx, sy, &p);
  DrawDetections(f, sx, sy, &p);
}

QString CaptionOf(const QString& name, const StepDiagnostics* d, const FrameFeatures* f) {
  if (d == nullptr && f == nullptr) return name + QObject::tr(": no step at this frame");
  QStringList parts;
  if (d != nullptr && d->features >= 0) parts << QObject::tr("%1 features").arg(d->features);
  if (d != nullptr && d->matches >= 0) parts << QObject::tr("%1 matches").arg(d->matches);
  if (d != nullptr && d->inliers >= 0) parts << QObject::tr("%1 inliers").arg(d->inliers);
  if (d != nullptr && d->ransac_iterations >= 0) parts << QObject::tr("%1 RANSAC it.").arg(d->ransac_iterations);
  if (d != nullptr && std::isfinite(d->nis)) parts << QObject::tr("NIS %1").arg(d->nis, 0, 'f', 1);
  if (d != nullptr && d->people >= 0) {
    parts << QObject::tr("%n people", nullptr, d->people);
  } else if (f != nullptr && !f->detections.empty()) {
    parts << QObject::tr("%n people boxes", nullptr, static_cast<int>(f->detections.size()));
  }
  if (d != nullptr && d->flow_direction >= 0) {
    static const char* const kFlow[] = {"stop", "forward", "back", "left", "right"};
    parts << QObject::tr("flow %1").arg(d->flow_direction <= 4 ? kFlow[d->flow_direction] : "?");
  }
  QString s = name + ": " + parts.join(", ");
  if (d != nullptr && d->tracking_failed) s += QObject::tr(" — tracking failed (motion unknown)");
  return s;
}

}  // namespace

CameraPanel::CameraPanel(QWidget* parent) : QLabel(parent) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(160, 120);
  setStyleSheet("background: #2b2b2b; color: #bbbbbb");
  setLog(nullptr);
}

void CameraPanel::setLog(const SensorLog* log) {
  log_ = log;
  cursor_ = -1;
  run_ = nullptr;
  frame_ = nullptr;
  shown_ = -1;
  shows_image_ = false;
  shown_features_ = nullptr;
  caption_.clear();
  setPixmap({});
  setText(log_ && log_->has_camera ? tr("camera: move the timeline") : tr("No camera in this log"));
}

void CameraPanel::setRun(const RunResult* run, const QString& name) {
  if (run == run_ && name == run_name_) return;
  run_ = run;
  run_name_ = name;
  if (!showFrame(/*force=*/true)) redraw();
}

void CameraPanel::setCursor(Timestamp stamp) {
  cursor_ = stamp;
  showFrame(/*force=*/false);
}

bool CameraPanel::showFrame(bool force) {
  if (!log_ || !log_->has_camera || cursor_ < 0) return false;
  Timestamp at = cursor_;
  // With a run, the last frame it kept features for: its steps may sit
  // between frames (the consensus filter's scans).
  if (run_ != nullptr) {
    if (const FrameFeatures* f = LastAtOrBefore(run_->features, cursor_)) at = f->stamp;
  }
  // The last RGB-D frame at or before `at`.
  std::size_t i = log_->Seek(at + 1);
  const RgbdFrame* frame = nullptr;
  while (i > 0 && frame == nullptr) frame = std::get_if<RgbdFrame>(&(*log_)[--i]);
  if (frame == nullptr) return false;
  if (frame->stamp == shown_ && !force) return true;
  shown_ = frame->stamp;
  frame_ = frame;
  redraw();
  return true;
}

void CameraPanel::redraw() {
  shown_features_ = nullptr;
  caption_.clear();
  if (!log_ || shown_ < 0) return;
  if (frame_ == nullptr) return;
  auto rgb = frame_->Rgb();
  if (!rgb.ok() || (*rgb)->type != PixelType::kU8 || ((*rgb)->channels != 3 && (*rgb)->channels != 1)) {
    shows_image_ = false;
    setPixmap({});
    setText(rgb.ok() ? tr("unsupported image format") : QString::fromStdString(rgb.status().message()));
    return;
  }
  const Image& im = **rgb;
  const QImage view(im.data.data(), im.width, im.height, im.width * im.channels,
                    im.channels == 3 ? QImage::Format_RGB888 : QImage::Format_Grayscale8);
  QImage shown =
      view.scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation).convertToFormat(QImage::Format_RGB32);
  if (run_ != nullptr) {
    shown_features_ = AtStamp(run_->features, shown_);
    if (shown_features_ != nullptr) DrawFeatures(*shown_features_, &shown);
    // The step that used this frame: the first at or after it.
    const StepDiagnostics* step = FirstAtOrAfter(run_->diagnostics, shown_);
    if (step != nullptr && shown_features_ == nullptr && step->stamp != shown_) step = nullptr;
    caption_ = CaptionOf(run_name_, step, shown_features_);
    QPainter p(&shown);
    p.fillRect(QRect(0, shown.height() - 18, shown.width(), 18), QColor(0, 0, 0, 160));
    p.setPen(Qt::white);
    p.drawText(QRect(4, shown.height() - 18, shown.width() - 8, 18), Qt::AlignVCenter | Qt::AlignLeft, caption_);
  }
  setPixmap(QPixmap::fromImage(shown));
  shows_image_ = true;
}

}  // namespace locstudio
