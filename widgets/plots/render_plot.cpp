// Headless rendering of a PlotSpec: the chart laid out in a QGraphicsScene
// and painted into a QImage (PNG) or a QSvgGenerator (SVG). A QApplication
// on the offscreen platform is created when none exists.

#include <QtCharts/QChart>
#include <QtCore/QBuffer>
#include <QtCore/QByteArray>
#include <QtGui/QImage>
#include <QtGui/QPainter>
#include <QtSvg/QSvgGenerator>
#include <QtWidgets/QApplication>
#include <QtWidgets/QGraphicsScene>

#include <sys/stat.h>
#include <unistd.h>

#include <memory>
#include <string>

#include "engine/core/file_util.h"
#include "widgets/plots/chart_builder.h"
#include "widgets/plots/plot_spec.h"

namespace locstudio::plots {

namespace {

// The process's QApplication: the existing one, or one made here on the
// offscreen platform (so the batch tool never needs a display). Qt allows
// one per process; it is intentionally never destroyed.
Status EnsureApplication() {
  if (QCoreApplication::instance() != nullptr) {
    if (qobject_cast<QApplication*>(QCoreApplication::instance()) == nullptr) {
      return Unsupported("plots: a QCoreApplication/QGuiApplication exists; Qt Charts needs a QApplication");
    }
    return Status::Ok();
  }
  static int argc = 1;
  static char arg0[] = "locstudio";
  static char* argv[] = {arg0, nullptr};
  qputenv("QT_QPA_PLATFORM", "offscreen");
  if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
    // Qt wants a private runtime folder and warns on stderr without one.
    const std::string dir = "/tmp/runtime-" + std::to_string(getuid());
    mkdir(dir.c_str(), 0700);
    qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir));
  }
  static QApplication* app = new QApplication(argc, argv);
  (void)app;
  return Status::Ok();
}

Status CheckSize(int width_px, int height_px) {
  if (width_px < 16 || width_px > 8192 || height_px < 16 || height_px > 8192) {
    return InvalidArgument("plot size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                           " px is outside 16..8192");
  }
  return Status::Ok();
}

// Lays the chart out at the size and paints it.
void Paint(const PlotSpec& spec, QPaintDevice* device, int width_px, int height_px) {
  QGraphicsScene scene;
  QChart* chart = BuildChart(spec);  // owned by the scene
  scene.addItem(chart);
  chart->setGeometry(QRectF(0, 0, width_px, height_px));
  scene.setSceneRect(0, 0, width_px, height_px);
  QPainter painter(device);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setRenderHint(QPainter::TextAntialiasing);
  scene.render(&painter, QRectF(0, 0, width_px, height_px), QRectF(0, 0, width_px, height_px));
  painter.end();
}

}  // namespace

Expected<std::string> RenderPlotPngBytes(const PlotSpec& spec, int width_px, int height_px) {
  LS_RETURN_IF_ERROR(CheckSize(width_px, height_px));
  LS_RETURN_IF_ERROR(ValidatePlotSpec(spec));
  LS_RETURN_IF_ERROR(EnsureApplication());
  QImage image(width_px, height_px, QImage::Format_RGB32);
  image.fill(Qt::white);
  Paint(spec, &image, width_px, height_px);
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) return IoError("plot '" + spec.title + "': PNG encoding failed");
  return std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

Status RenderPlotPng(const PlotSpec& spec, const std::string& path, int width_px, int height_px) {
  LS_ASSIGN_OR_RETURN(const std::string png, RenderPlotPngBytes(spec, width_px, height_px));
  return WriteFileAtomic(path, png);
}

Status RenderPlotSvg(const PlotSpec& spec, const std::string& path, int width_px, int height_px) {
  LS_RETURN_IF_ERROR(CheckSize(width_px, height_px));
  LS_RETURN_IF_ERROR(ValidatePlotSpec(spec));
  LS_RETURN_IF_ERROR(EnsureApplication());
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator svg;
  svg.setOutputDevice(&buffer);
  svg.setSize(QSize(width_px, height_px));
  svg.setViewBox(QRect(0, 0, width_px, height_px));
  svg.setTitle(QString::fromStdString(spec.title));
  Paint(spec, &svg, width_px, height_px);
  return WriteFileAtomic(path, std::string(bytes.constData(), static_cast<std::size_t>(bytes.size())));
}

}  // namespace locstudio::plots
