#pragma once
// MapView: the studio's central map, a QOpenGLWidget (OpenGL 3.3 core)
// that draws a RenderScene with engine/render's Renderer. Pan by dragging
// (left with the pan tool, middle always), zoom with the wheel about the
// cursor; hover reports map coordinates and the cell value. Tools edit the
// MapDocument (brush, line, rectangle) or place a ground-truth point
// (press at the position, drag for the heading; a new point may sit on an
// old one). With the pan tool, an existing GT point is dragged by its marker (position) or by the
// tip of its heading tick (heading); a click without a drag reports the map
// point (keyframe picking). With LOCSTUDIO_TRACE set,
// the GL set-up and frame times are printed to stderr.

#include <cstdint>
#include <memory>
#include <optional>

#include <QOpenGLWidget>
#include <QPoint>

#include "engine/render/render_scene.h"
#include "widgets/studio/map_document.h"

namespace locstudio {

class Renderer;

class MapView : public QOpenGLWidget {
  Q_OBJECT

 public:
  enum class Tool { kPan, kBrush, kLine, kRect, kPlaceGtPoint };

  explicit MapView(QWidget* parent = nullptr);
  ~MapView() override;

  RenderScene& scene() { return scene_; }
  void setDocument(MapDocument* document) { document_ = document; }
  void setTool(Tool tool) { tool_ = tool; }
  Tool tool() const { return tool_; }
  // Widget position of GT point `index`'s marker / heading-tick tip.
  QPointF gtPointPixel(int index, bool handle) const;
  void setPaint(MapLayer layer, std::int8_t value, int radius_cells);
  // Frames the scene's content at the next paint.
  void fitView() { fit_pending_ = true; update(); }
  void zoomBy(double factor, QPointF pixel);
  QString renderError() const { return render_error_; }
  // Map-frame point under a widget position.
  Eigen::Vector2d toMap(QPointF widget_pos) const;
  QPointF toWidget(const Eigen::Vector2d& p_map) const;

 signals:
  void hovered(double x_m, double y_m, bool on_map, int cell_value);
  void gtPointPlaced(double x_m, double y_m, double yaw_rad, bool has_yaw);
  // An existing point (index into scene().gt_points) dragged to a new place / heading.
  void gtPointMoved(int index, double x_m, double y_m);
  void gtPointTurned(int index, double yaw_rad);
  void clicked(double x_m, double y_m);
  void renderFailed(const QString& message);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void releaseRenderer();
  std::optional<Eigen::Vector2i> cellAt(QPointF pos) const;
  // The GT point whose marker (or, with `handle`, heading tip) is under `pos`, or -1.
  int gtPointAt(QPointF pos, bool handle) const;
  Eigen::Vector2d headingTip(const RenderScene::GtPointLayer& g) const;
  enum class Drag { kNone, kMove, kTurn };
  Drag drag_ = Drag::kNone;
  int drag_index_ = -1;
  std::unique_ptr<Renderer> renderer_;
  RenderScene scene_;
  MapDocument* document_ = nullptr;
  Tool tool_ = Tool::kPan;
  MapLayer paint_layer_ = MapLayer::kMap;
  std::int8_t paint_value_ = 100;
  int paint_radius_ = 1;
  bool fit_pending_ = true;
  bool panning_ = false;
  bool pressed_ = false;
  QPointF last_pos_;
  QPointF press_pos_;
  Eigen::Vector2i last_cell_ = Eigen::Vector2i::Zero();
  QString render_error_;
};

}  // namespace locstudio
