#include "widgets/studio/map_view.h"

#include <cmath>
#include <cstdio>

#include <QDateTime>
#include <QElapsedTimer>

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QWheelEvent>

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

}  // namespace

MapView::MapView(QWidget* parent) : QOpenGLWidget(parent) {
  setFormat(CoreFormat());
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  scene_.title.clear();
}

MapView::~MapView() { releaseRenderer(); }

void MapView::releaseRenderer() {
  if (!renderer_) return;
  makeCurrent();
  renderer_.reset();
  doneCurrent();
}

void MapView::setPaint(MapLayer layer, std::int8_t value, int radius_cells) {
  paint_layer_ = layer;
  paint_value_ = value;
  paint_radius_ = radius_cells;
}

void MapView::initializeGL() {
  QOpenGLContext* ctx = context();
  connect(ctx, &QOpenGLContext::aboutToBeDestroyed, this, &MapView::releaseRenderer, Qt::DirectConnection);
  QElapsedTimer trace;
  trace.start();
  auto renderer = Renderer::Create([ctx](const char* name) -> GlProc { return ctx->getProcAddress(name); });
  if (!renderer.ok()) {
    render_error_ = QString::fromStdString(renderer.status().message());
    emit renderFailed(render_error_);
    return;
  }
  renderer_ = std::move(*renderer);
  if (qEnvironmentVariableIsSet("LOCSTUDIO_TRACE")) std::fprintf(stderr, "initializeGL %lld ms\n", trace.elapsed());
}

void MapView::paintGL() {
  if (!renderer_) return;
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(std::lround(width() * dpr)), h = static_cast<int>(std::lround(height() * dpr));
  scene_.fit_view = false;
  if (fit_pending_ && w > 0 && h > 0) {
    scene_.view_2d = FitView2D(scene_, w, h);
    fit_pending_ = false;
  }
  // Preview of a line / rectangle being drawn, or of a GT point's heading.
  const std::size_t layers = scene_.trajectories.size();
  if (pressed_ && (tool_ == Tool::kLine || tool_ == Tool::kRect || tool_ == Tool::kPlaceGtPoint)) {
    const Eigen::Vector2d a = toMap(press_pos_), b = toMap(last_pos_);
    RenderScene::TrajectoryLayer preview{"", {}, Rgba::Hex(0xff7f0e), 2.0f};
    if (tool_ == Tool::kRect) preview.points = {a, {b.x(), a.y()}, b, {a.x(), b.y()}, a};
    else preview.points = {a, b};
    scene_.trajectories.push_back(std::move(preview));
  }
  QElapsedTimer trace;
  trace.start();
  const Status s = renderer_->Render(scene_, w, h);
  if (qEnvironmentVariableIsSet("LOCSTUDIO_TRACE")) std::fprintf(stderr, "paintGL %lld ms at %lld\n", trace.elapsed(), QDateTime::currentMSecsSinceEpoch() % 100000);
  scene_.trajectories.resize(layers);
  if (!s.ok() && render_error_.isEmpty()) {
    render_error_ = QString::fromStdString(s.message());
    emit renderFailed(render_error_);
  }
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
  update();
}

void MapView::mousePressEvent(QMouseEvent* event) {
  last_pos_ = press_pos_ = event->position();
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
  update();
}

void MapView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  if (panning_) {
    const qreal dpr = devicePixelRatioF();
    const double m = scene_.view_2d.m_per_px * dpr;
    scene_.view_2d.center += Eigen::Vector2d(-(pos.x() - last_pos_.x()) * m, (pos.y() - last_pos_.y()) * m);
    update();
  } else if (pressed_ && tool_ == Tool::kBrush && document_) {
    if (auto c = cellAt(pos); c && *c != last_cell_) {
      document_->strokeCells(LineCells(*document_->grid(paint_layer_), last_cell_, *c, paint_radius_), paint_value_);
      last_cell_ = *c;
    }
  } else if (pressed_) {
    update();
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
  if (panning_) {
    panning_ = false;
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
  update();
}

void MapView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0.0) zoomBy(std::pow(0.85, steps), event->position());
  event->accept();
}

}  // namespace locstudio
