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
  if (event->button() == Qt::LeftButton && tool_ == Tool::kPan) {
    // The heading tip first: it may lie on another point's marker.
    if (const int h = gtPointAt(press_pos_, true); h >= 0) {
      drag_ = Drag::kTurn;
      drag_index_ = h;
    } else if (const int m = gtPointAt(press_pos_, false); m >= 0) {
      drag_ = Drag::kMove;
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
  update();
}

void MapView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  if (drag_ != Drag::kNone && static_cast<std::size_t>(drag_index_) < scene_.gt_points.size()) {
    auto& g = scene_.gt_points[static_cast<std::size_t>(drag_index_)];  // preview until the release
    const Eigen::Vector2d p = toMap(pos);
    if (drag_ == Drag::kMove) g.gt = p;
    else g.yaw = std::atan2(p.y() - g.gt.y(), p.x() - g.gt.x());
    g.estimate.reset();
    update();
  } else if (panning_) {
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
  update();
}

void MapView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0.0) zoomBy(std::pow(0.85, steps), event->position());
  event->accept();
}

}  // namespace locstudio
