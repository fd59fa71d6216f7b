#include "widgets/studio/map_view.h"

#include <cmath>
#include <cstdio>

#include <QDateTime>
#include <QElapsedTimer>
#include <QGuiApplication>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLWidget>
#include <QPainter>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include "engine/render/offscreen_context.h"
#include "engine/render/renderer.h"
#include "widgets/studio/map_tools.h"

namespace locstudio {

namespace {

QSurfaceFormat CoreFormat() {
  QSurfaceFormat f;
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  return f;
}

bool Trace() { return qEnvironmentVariableIsSet("LOCSTUDIO_TRACE"); }

}  // namespace

// The hardware canvas: a QOpenGLWidget filling the view. It takes no mouse
// events (they reach the MapView underneath) and draws through the view.
class GlCanvas : public QOpenGLWidget {
 public:
  explicit GlCanvas(MapView* view) : QOpenGLWidget(view), view_(view) {
    setFormat(CoreFormat());
    setAttribute(Qt::WA_TransparentForMouseEvents);
  }
  ~GlCanvas() override { release(); }

 protected:
  void initializeGL() override {
    QOpenGLContext* ctx = context();
    connect(
        ctx, &QOpenGLContext::aboutToBeDestroyed, this, [this] { release(); }, Qt::DirectConnection);
    QElapsedTimer trace;
    trace.start();
    auto renderer = Renderer::Create([ctx](const char* name) -> GlProc { return ctx->getProcAddress(name); });
    if (!renderer.ok()) {
      view_->reportRenderStatus(renderer.status());
      return;
    }
    renderer_ = std::move(*renderer);
    if (Trace()) std::fprintf(stderr, "initializeGL %lld ms\n", trace.elapsed());
  }
  void paintGL() override {
    if (!renderer_) return;
    const qreal dpr = devicePixelRatioF();
    view_->drawFrame(*renderer_, static_cast<int>(std::lround(width() * dpr)),
                     static_cast<int>(std::lround(height() * dpr)));
  }

 private:
  void release() {
    if (!renderer_) return;
    makeCurrent();
    renderer_.reset();  // GL objects go while the context is current
    doneCurrent();
  }
  MapView* view_;
  std::unique_ptr<Renderer> renderer_;
};

bool MapView::HardwareGlAvailable() {
  static const bool available = [] {
    if (qEnvironmentVariableIntValue("LOCSTUDIO_SOFTWARE_MAP") != 0) return false;
    const QString platform = QGuiApplication::platformName();
    if (platform == "offscreen" || platform == "minimal") return false;
    QOpenGLContext context;
    context.setFormat(CoreFormat());
    if (!context.create()) return false;
    const QSurfaceFormat got = context.format();
    if (got.profile() != QSurfaceFormat::CoreProfile || got.version() < qMakePair(3, 3)) return false;
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!surface.isValid() || !context.makeCurrent(&surface)) return false;
    context.doneCurrent();
    return true;
  }();
  return available;
}

MapView::MapView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  scene_.title.clear();
  if (HardwareGlAvailable()) {
    gl_canvas_ = new GlCanvas(this);
    gl_canvas_->setGeometry(rect());
  } else {
    setAttribute(Qt::WA_OpaquePaintEvent);
    if (Trace()) std::fprintf(stderr, "map view: no OpenGL 3.3 context from the platform; drawing through OSMesa\n");
  }
}

MapView::~MapView() {
  delete gl_canvas_;  // its GL objects go before the view's members
  gl_canvas_ = nullptr;
  if (soft_renderer_ && soft_context_ && soft_context_->MakeCurrent().ok()) soft_renderer_.reset();
}

QString MapView::canvasKind() const {
  return gl_canvas_ ? QStringLiteral("opengl") : QStringLiteral("software (OSMesa)");
}

void MapView::refresh() {
  if (gl_canvas_)
    gl_canvas_->update();
  else
    update();
}

void MapView::resizeEvent(QResizeEvent* event) {
  if (gl_canvas_) gl_canvas_->setGeometry(rect());
  QWidget::resizeEvent(event);
}

void MapView::setPaint(MapLayer layer, std::int8_t value, int radius_cells) {
  paint_layer_ = layer;
  paint_value_ = value;
  paint_radius_ = radius_cells;
}

void MapView::reportRenderStatus(const Status& s) {
  if (s.ok() || !render_error_.isEmpty()) return;
  render_error_ = QString::fromStdString(s.message());
  emit renderFailed(render_error_);
}

void MapView::setView3D(bool on) {
  if (on == view3D()) return;
  scene_.view = on ? RenderScene::ViewMode::k3D : RenderScene::ViewMode::k2D;
  pressed_ = panning_ = false;
  orbit_ = Orbit::kNone;
  refresh();
}

void MapView::drawFrame(Renderer& renderer, int w, int h) {
  scene_.fit_view = false;
  if (fit_pending_ && w > 0 && h > 0) {
    scene_.view_2d = FitView2D(scene_, w, h);
    fit_3d_pending_ = true;  // a new scene: the 3-D camera frames it too
    fit_pending_ = false;
  }
  if (view3D() && fit_3d_pending_ && w > 0 && h > 0) {
    // Framed on the map, runs and voxels: people walk far off the map.
    auto people = std::move(scene_.people);
    scene_.people.clear();
    scene_.camera_3d = FitOrbitCamera(scene_, w, h);
    scene_.people = std::move(people);
    fit_3d_pending_ = false;
  }
  // Preview of a line / rectangle being drawn, or of a GT point's heading.
  const std::size_t layers = scene_.trajectories.size();
  if (pressed_ && (tool_ == Tool::kLine || tool_ == Tool::kRect || tool_ == Tool::kPlaceGtPoint)) {
    const Eigen::Vector2d a = toMap(press_pos_), b = toMap(last_pos_);
    RenderScene::TrajectoryLayer preview{"", {}, Rgba::Hex(0xff7f0e), 2.0f};
    if (tool_ == Tool::kRect)
      preview.points = {a, {b.x(), a.y()}, b, {a.x(), b.y()}, a};
    else
      preview.points = {a, b};
    scene_.trajectories.push_back(std::move(preview));
  }
  QElapsedTimer trace;
  trace.start();
  const Status s = renderer.Render(scene_, w, h);
  if (Trace()) {
    std::fprintf(stderr, "frame %lld ms at %lld\n", trace.elapsed(), QDateTime::currentMSecsSinceEpoch() % 100000);
  }
  scene_.trajectories.resize(layers);
  reportRenderStatus(s);
}

QImage MapView::renderSoftware() {
  const qreal dpr = devicePixelRatioF();
  const int w = std::max(1, static_cast<int>(std::lround(width() * dpr)));
  const int h = std::max(1, static_cast<int>(std::lround(height() * dpr)));
  if (!soft_context_) {
    auto context = OffscreenContext::Create(w, h);
    if (!context.ok()) {
      reportRenderStatus(context.status());
      return {};
    }
    soft_context_ = std::move(*context);
  }
  Status s = soft_context_->width() == w && soft_context_->height() == h ? soft_context_->MakeCurrent()
                                                                         : soft_context_->Resize(w, h);
  if (s.ok() && !soft_renderer_) {
    auto renderer = Renderer::Create(OffscreenContext::GetProcFn());
    if (renderer.ok())
      soft_renderer_ = std::move(*renderer);
    else
      s = renderer.status();
  }
  if (!s.ok()) {
    reportRenderStatus(s);
    return {};
  }
  drawFrame(*soft_renderer_, w, h);
  auto pixels = soft_context_->ReadPixels();
  if (!pixels.ok()) {
    reportRenderStatus(pixels.status());
    return {};
  }
  QImage image(pixels->data.data(), w, h, w * 3, QImage::Format_RGB888);
  image = image.copy();  // own the bytes
  image.setDevicePixelRatio(dpr);
  return image;
}

void MapView::paintEvent(QPaintEvent*) {
  if (gl_canvas_) return;  // the canvas child paints
  QPainter painter(this);
  const QImage image = renderSoftware();
  if (image.isNull()) {
    painter.fillRect(rect(), palette().window());
    painter.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, tr("The map cannot be drawn: %1").arg(render_error_));
    return;
  }
  painter.drawImage(QPointF(0, 0), image);
}

QImage MapView::grabFramebuffer() {
  if (gl_canvas_) return static_cast<GlCanvas*>(gl_canvas_)->grabFramebuffer();
  return renderSoftware();
}

Eigen::Vector2d MapView::toMap(QPointF pos) const {
  const qreal dpr = devicePixelRatioF();
  return scene_.view_2d.PixelToWorld({pos.x() * dpr, pos.y() * dpr}, static_cast<int>(width() * dpr),
                                     static_cast<int>(height() * dpr));
}

QPointF MapView::toWidget(const Eigen::Vector2d& p_map) const {
  const qreal dpr = devicePixelRatioF();
  const Eigen::Vector2d px =
      scene_.view_2d.WorldToPixel(p_map, static_cast<int>(width() * dpr), static_cast<int>(height() * dpr));
  return {px.x() / dpr, px.y() / dpr};
}

std::optional<Eigen::Vector2i> MapView::cellAt(QPointF pos) const {
  const OccupancyGrid* g = document_ ? document_->grid(paint_layer_) : nullptr;
  if (g == nullptr || g->empty()) return std::nullopt;
  return ClampedCell(*g, toMap(pos));
}

void MapView::zoomBy(double factor, QPointF pixel) {
  const Eigen::Vector2d before = toMap(pixel);
  scene_.view_2d.m_per_px = std::clamp(scene_.view_2d.m_per_px * factor, 1e-4, 10.0);
  const Eigen::Vector2d after = toMap(pixel);
  scene_.view_2d.center += before - after;
  refresh();
}

Eigen::Vector2d MapView::headingTip(const RenderScene::GtPointLayer& g) const {
  // The renderer's heading tick is 18 px long (engine/render/scene_builder.cpp).
  const double yaw = g.yaw.value_or(0.0);
  return g.gt + 18.0 * scene_.view_2d.m_per_px * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
}

QPointF MapView::gtPointPixel(int index, bool handle) const {
  if (index < 0 || static_cast<std::size_t>(index) >= scene_.gt_points.size()) return {};
  const auto& g = scene_.gt_points[static_cast<std::size_t>(index)];
  return toWidget(handle ? headingTip(g) : g.gt);
}

int MapView::gtPointAt(QPointF pos, bool handle) const {
  int best = -1;
  double best_d = handle ? 6.0 : 8.0;  // px
  for (std::size_t i = 0; i < scene_.gt_points.size(); ++i) {
    const auto& g = scene_.gt_points[i];
    if (handle && !g.yaw) continue;
    const QPointF d = toWidget(handle ? headingTip(g) : g.gt) - pos;
    const double dist = std::hypot(d.x(), d.y());
    if (dist <= best_d) {
      best_d = dist;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void MapView::mousePressEvent(QMouseEvent* event) {
  last_pos_ = press_pos_ = event->position();
  drag_ = Drag::kNone;
  if (view3D()) {
    const bool move = event->button() == Qt::RightButton || event->modifiers().testFlag(Qt::ShiftModifier);
    orbit_ = move ? Orbit::kMove : Orbit::kTurn;
    return;
  }
  if (event->button() == Qt::LeftButton && tool_ == Tool::kPan) {
    // The heading tip first: it may lie on another point's marker.
    if (const int h = gtPointAt(press_pos_, true); h >= 0) {
      drag_ = Drag::kTurn;
      drag_index_ = h;
    } else if (const int m = gtPointAt(press_pos_, false); m >= 0) {
      // Shift: turn it by its marker, which also gives a point without a heading (no tick to grab) one.
      drag_ = event->modifiers().testFlag(Qt::ShiftModifier) ? Drag::kTurn : Drag::kMove;
      drag_index_ = m;
    }
    if (drag_ != Drag::kNone) {
      setCursor(Qt::ClosedHandCursor);
      return;
    }
  }
  if (event->button() == Qt::MiddleButton || (event->button() == Qt::LeftButton && tool_ == Tool::kPan)) {
    panning_ = true;
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  pressed_ = true;
  if (tool_ == Tool::kBrush && document_) {
    if (auto c = cellAt(event->position())) {
      document_->beginStroke(paint_layer_);
      document_->strokeCells(BrushCells(*document_->grid(paint_layer_), *c, paint_radius_), paint_value_);
      last_cell_ = *c;
    }
  }
  refresh();
}

void MapView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  if (view3D()) {
    orbit3D(pos - last_pos_);
    last_pos_ = pos;
    return;
  }
  if (drag_ != Drag::kNone && static_cast<std::size_t>(drag_index_) < scene_.gt_points.size()) {
    auto& g = scene_.gt_points[static_cast<std::size_t>(drag_index_)];  // preview until the release
    const Eigen::Vector2d p = toMap(pos);
    if (drag_ == Drag::kMove)
      g.gt = p;
    else
      g.yaw = std::atan2(p.y() - g.gt.y(), p.x() - g.gt.x());
    g.estimate.reset();
    refresh();
  } else if (panning_) {
    const qreal dpr = devicePixelRatioF();
    const double m = scene_.view_2d.m_per_px * dpr;
    scene_.view_2d.center += Eigen::Vector2d(-(pos.x() - last_pos_.x()) * m, (pos.y() - last_pos_.y()) * m);
    refresh();
  } else if (pressed_ && tool_ == Tool::kBrush && document_) {
    if (auto c = cellAt(pos); c && *c != last_cell_) {
      document_->strokeCells(LineCells(*document_->grid(paint_layer_), last_cell_, *c, paint_radius_), paint_value_);
      last_cell_ = *c;
    }
  } else if (pressed_) {
    refresh();
  }
  last_pos_ = pos;
  const Eigen::Vector2d p = toMap(pos);
  const OccupancyGrid* g = document_ ? document_->map() : scene_.grid;
  if (g != nullptr) {
    if (auto c = g->WorldToCell(p)) {
      emit hovered(p.x(), p.y(), true, g->At(c->x(), c->y()));
      return;
    }
  }
  emit hovered(p.x(), p.y(), false, 0);
}

void MapView::mouseReleaseEvent(QMouseEvent* event) {
  if (view3D()) {
    orbit_ = Orbit::kNone;
    return;
  }
  const QPointF moved = event->position() - press_pos_;
  const bool was_click = std::hypot(moved.x(), moved.y()) < 4.0;
  if (drag_ != Drag::kNone) {
    const Drag drag = drag_;
    drag_ = Drag::kNone;
    unsetCursor();
    if (was_click) return;  // a click on a point is no edit
    const Eigen::Vector2d p = toMap(event->position());
    if (drag == Drag::kMove) {
      emit gtPointMoved(drag_index_, p.x(), p.y());
    } else if (static_cast<std::size_t>(drag_index_) < scene_.gt_points.size()) {
      const Eigen::Vector2d c = scene_.gt_points[static_cast<std::size_t>(drag_index_)].gt;
      emit gtPointTurned(drag_index_, std::atan2(p.y() - c.y(), p.x() - c.x()));
    }
    return;
  }
  if (panning_) {
    panning_ = false;
    if (was_click && event->button() == Qt::LeftButton) {
      const Eigen::Vector2d p = toMap(event->position());
      emit clicked(p.x(), p.y());
    }
    return;
  }
  if (!pressed_ || event->button() != Qt::LeftButton) return;
  pressed_ = false;
  last_pos_ = event->position();
  if (tool_ == Tool::kBrush && document_) {
    document_->endStroke(tr("Brush"));
  } else if ((tool_ == Tool::kLine || tool_ == Tool::kRect) && document_) {
    const auto a = cellAt(press_pos_), b = cellAt(last_pos_);
    if (a && b) {
      const OccupancyGrid& g = *document_->grid(paint_layer_);
      document_->paint(paint_layer_, tool_ == Tool::kLine ? LineCells(g, *a, *b, paint_radius_) : RectCells(g, *a, *b),
                       paint_value_, tool_ == Tool::kLine ? tr("Line") : tr("Rectangle"));
    }
  } else if (tool_ == Tool::kPlaceGtPoint) {
    const Eigen::Vector2d a = toMap(press_pos_), b = toMap(last_pos_);
    const QPointF d = last_pos_ - press_pos_;
    const bool has_yaw = std::hypot(d.x(), d.y()) > 6.0;
    emit gtPointPlaced(a.x(), a.y(), has_yaw ? std::atan2(b.y() - a.y(), b.x() - a.x()) : 0.0, has_yaw);
  }
  refresh();
}

// A drag of `d` widget pixels in the 3-D view: orbit (about a quarter turn
// per 150 px), or move the target over the floor under the cursor's motion.
void MapView::orbit3D(QPointF d) {
  OrbitCamera& cam = scene_.camera_3d;
  if (orbit_ == Orbit::kTurn) {
    cam.azimuth_rad -= 0.01 * d.x();
    cam.elevation_rad = std::clamp(cam.elevation_rad + 0.01 * d.y(), 0.05, 1.55);
  } else if (orbit_ == Orbit::kMove) {
    const double m =
        cam.MetresPerPixelAtTarget(std::max(1, static_cast<int>(height() * devicePixelRatioF()))) * devicePixelRatioF();
    // The camera looks from its azimuth towards the target: right and forward on the floor.
    const Eigen::Vector3d forward(-std::cos(cam.azimuth_rad), -std::sin(cam.azimuth_rad), 0.0);
    const Eigen::Vector3d right(forward.y(), -forward.x(), 0.0);
    cam.target += m * (-d.x() * right + d.y() * forward / std::max(0.2, std::sin(cam.elevation_rad)));
  } else {
    return;
  }
  refresh();
}

void MapView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0.0 && view3D()) {
    scene_.camera_3d.distance_m = std::clamp(scene_.camera_3d.distance_m * std::pow(0.85, steps), 0.5, 5000.0);
    refresh();
  } else if (steps != 0.0) {
    zoomBy(std::pow(0.85, steps), event->position());
  }
  event->accept();
}

}  // namespace locstudio
