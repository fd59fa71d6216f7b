#pragma once
// MapView: the studio's central map. It draws a RenderScene with
// engine/render's Renderer, through one of two canvases chosen once per
// process (MapView::HardwareGlAvailable): a QOpenGLWidget child (OpenGL 3.3
// core) when the platform can make such a context, else the engine's own
// OSMesa context rendering into an image that the view paints — the same
// pictures, on the CPU (QT_QPA_PLATFORM=offscreen or minimal, a remote
// session without GLX; LOCSTUDIO_SOFTWARE_MAP=1 forces it). Pan by dragging
// (left with the pan tool, middle always), zoom with the wheel about the
// cursor; hover reports map coordinates and the cell value. Tools edit the
// MapDocument (brush, line, rectangle) or place a ground-truth point
// (press at the position, drag for the heading; a new point may sit on an
// old one). With the pan tool, an existing GT point is dragged by its marker (position) or by the
// tip of its heading tick (heading), or by its marker with Shift held
// (heading: the way to give one to a point without a tick); a click without
// a drag reports the map point (keyframe picking). With LOCSTUDIO_TRACE set,
// the GL set-up and frame times are printed to stderr.
//
// The 3-D view (setView3D) shows the same scene from an orbit camera, with
// the OctoMap's voxels: drag to orbit (left or middle button), Shift-drag or
// right-drag to move the target over the floor, wheel to come closer. Tools
// do not edit in 3-D and clicks pick nothing.

#include <cstdint>
#include <memory>
#include <optional>

#include <QImage>
#include <QPoint>
#include <QWidget>

#include "engine/core/status.h"
#include "engine/render/render_scene.h"
#include "widgets/studio/map_document.h"

namespace locstudio {

class OffscreenContext;
class Renderer;

class MapView : public QWidget {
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
  void fitView() {
    fit_pending_ = true;
    refresh();
  }
  void setView3D(bool on);
  bool view3D() const { return scene_.view == RenderScene::ViewMode::k3D; }
  void zoomBy(double factor, QPointF pixel);
  QString renderError() const { return render_error_; }
  // Renders the current view now and returns it (the framebuffer of the GL
  // canvas, or the software canvas's image).
  QImage grabFramebuffer();
  // Which canvas this view draws on: "opengl" or "software (OSMesa)".
  QString canvasKind() const;
  // Whether this process can make an OpenGL 3.3 core context through Qt's
  // platform (tested once, with an offscreen surface).
  static bool HardwareGlAvailable();
  // Schedules a repaint of the canvas.
  void refresh();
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
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  friend class GlCanvas;
  // Draws the scene (with the preview of a shape being drawn) into the
  // current context's framebuffer of w x h device pixels.
  void drawFrame(Renderer& renderer, int w, int h);
  void orbit3D(QPointF delta);
  void reportRenderStatus(const Status& s);
  // The software canvas: one OSMesa context and renderer, made on first use.
  QImage renderSoftware();
  std::optional<Eigen::Vector2i> cellAt(QPointF pos) const;
  // The GT point whose marker (or, with `handle`, heading tip) is under `pos`, or -1.
  int gtPointAt(QPointF pos, bool handle) const;
  Eigen::Vector2d headingTip(const RenderScene::GtPointLayer& g) const;
  enum class Drag { kNone, kMove, kTurn };
  Drag drag_ = Drag::kNone;
  int drag_index_ = -1;
  QWidget* gl_canvas_ = nullptr;  // null: the software canvas
  std::unique_ptr<OffscreenContext> soft_context_;
  std::unique_ptr<Renderer> soft_renderer_;
  RenderScene scene_;
  MapDocument* document_ = nullptr;
  Tool tool_ = Tool::kPan;
  MapLayer paint_layer_ = MapLayer::kMap;
  std::int8_t paint_value_ = 100;
  int paint_radius_ = 1;
  bool fit_pending_ = true;
  bool panning_ = false;
  enum class Orbit { kNone, kTurn, kMove };
  Orbit orbit_ = Orbit::kNone;  // a drag in the 3-D view
  bool fit_3d_pending_ = true;
  bool pressed_ = false;
  QPointF last_pos_;
  QPointF press_pos_;
  Eigen::Vector2i last_cell_ = Eigen::Vector2i::Zero();
  QString render_error_;
};

}  // namespace locstudio
