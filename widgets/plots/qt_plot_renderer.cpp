// Headless rendering of a PlotSpec with Qt Charts: the chart laid out in a
// QGraphicsScene and painted into a QImage (PNG) or a QSvgGenerator (SVG).

#include "widgets/plots/qt_plot_renderer.h"

#include <QtCharts/QAbstractAxis>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCore/QBuffer>
#include <QtCore/QByteArray>
#include <QtGui/QFontDatabase>
#include <QtGui/QImage>
#include <QtGui/QPainter>
#include <QtSvg/QSvgGenerator>
#include <QtWidgets/QApplication>
#include <QtWidgets/QGraphicsScene>

#include <string>

#include "resources/embedded.h"
#include "widgets/plots/chart_builder.h"

namespace locstudio::plots {

namespace {

Status CheckApplication() {
  if (qobject_cast<QApplication*>(QCoreApplication::instance()) == nullptr) {
    return Unsupported("plots: Qt Charts needs a QApplication (the program makes one; offscreen needs no display)");
  }
  return Status::Ok();
}

Status CheckRequest(const PlotSpec& spec, int width_px, int height_px) {
  LS_RETURN_IF_ERROR(ValidatePlotSize(width_px, height_px));
  LS_RETURN_IF_ERROR(ValidatePlotSpec(spec));
  return CheckApplication();
}

// The bundled DejaVu Sans (resources/fonts, compiled in) added to the
// application's fonts; its family name.
Expected<QString> LoadBundledFont() {
  const std::string_view ttf = resources::Find("fonts/DejaVuSans.ttf");
  if (ttf.empty()) return Status(StatusCode::kInternal, "plots: fonts/DejaVuSans.ttf is not embedded");
  const QByteArray bytes = QByteArray::fromRawData(ttf.data(), static_cast<qsizetype>(ttf.size()));
  const int id = QFontDatabase::addApplicationFontFromData(bytes);
  const QStringList families = id < 0 ? QStringList() : QFontDatabase::applicationFontFamilies(id);
  if (families.isEmpty()) return Status(StatusCode::kInternal, "plots: Qt cannot load the bundled DejaVu Sans");
  return families.front();
}

// Every text of the chart (title, axes, legend) in `family`, keeping sizes
// and weights.
void UseFontFamily(QChart* chart, const QString& family) {
  auto with_family = [&family](QFont f) {
    f.setFamily(family);
    return f;
  };
  chart->setTitleFont(with_family(chart->titleFont()));
  chart->legend()->setFont(with_family(chart->legend()->font()));
  for (QAbstractAxis* axis : chart->axes()) {
    axis->setTitleFont(with_family(axis->titleFont()));
    axis->setLabelsFont(with_family(axis->labelsFont()));
  }
}

// Lays the chart out at the size and paints it.
void Paint(const PlotSpec& spec, const QString& font_family, QPaintDevice* device, int width_px, int height_px) {
  QGraphicsScene scene;
  QChart* chart = BuildChart(spec);  // owned by the scene
  UseFontFamily(chart, font_family);
  scene.addItem(chart);
  chart->setGeometry(QRectF(0, 0, width_px, height_px));
  scene.setSceneRect(0, 0, width_px, height_px);
  QPainter painter(device);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setRenderHint(QPainter::TextAntialiasing);
  scene.render(&painter, QRectF(0, 0, width_px, height_px), QRectF(0, 0, width_px, height_px));
  painter.end();
}

std::string ToString(const QByteArray& bytes) {
  return std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

}  // namespace

Expected<std::unique_ptr<QtPlotRenderer>> QtPlotRenderer::Create() {
  LS_RETURN_IF_ERROR(CheckApplication());
  LS_ASSIGN_OR_RETURN(const QString family, LoadBundledFont());
  return std::unique_ptr<QtPlotRenderer>(new QtPlotRenderer(family.toStdString()));
}

Expected<std::string> QtPlotRenderer::RenderPng(const PlotSpec& spec, int width_px, int height_px) const {
  LS_RETURN_IF_ERROR(CheckRequest(spec, width_px, height_px));
  QImage image(width_px, height_px, QImage::Format_RGB32);
  image.fill(Qt::white);
  Paint(spec, QString::fromStdString(font_family_), &image, width_px, height_px);
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) return IoError("plot '" + spec.title + "': PNG encoding failed");
  return ToString(bytes);
}

Expected<std::string> QtPlotRenderer::RenderSvg(const PlotSpec& spec, int width_px, int height_px) const {
  LS_RETURN_IF_ERROR(CheckRequest(spec, width_px, height_px));
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator svg;
  svg.setOutputDevice(&buffer);
  svg.setSize(QSize(width_px, height_px));
  svg.setViewBox(QRect(0, 0, width_px, height_px));
  svg.setTitle(QString::fromStdString(spec.title));
  Paint(spec, QString::fromStdString(font_family_), &svg, width_px, height_px);
  return ToString(bytes);
}

}  // namespace locstudio::plots
