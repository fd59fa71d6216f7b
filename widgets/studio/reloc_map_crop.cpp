#include "widgets/studio/reloc_map_crop.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <QPainter>
#include <QPainterPath>

namespace locstudio {

namespace {

// Metres to pixels of the crop: y up in the map, down in the image.
struct CropView {
  Eigen::Vector2d centre;
  double m_per_px = 0.05;
  QSize size;
  QPointF ToPx(const Eigen::Vector2d& p) const {
    return {size.width() / 2.0 + (p.x() - centre.x()) / m_per_px,
            size.height() / 2.0 - (p.y() - centre.y()) / m_per_px};
  }
  Eigen::Vector2d ToMap(int px, int py) const {
    return {centre.x() + (px + 0.5 - size.width() / 2.0) * m_per_px,
            centre.y() - (py + 0.5 - size.height() / 2.0) * m_per_px};
  }
};

CropView FitView(const RelocAttempt& a, const std::optional<Pose2>& truth, QSize size, double context_m) {
  std::vector<Eigen::Vector2d> shown;
  for (const RelocCandidate& c : a.candidates) {
    shown.push_back(c.keyframe.pose.translation());
    shown.push_back(c.pose.translation());
  }
  for (const KeyframeCluster& k : a.observation.clusters) shown.push_back(k.centre_pose.translation());
  if (truth) shown.push_back(truth->translation());
  if (a.current) shown.push_back(a.current->translation());
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  if (!shown.empty()) lo = hi = shown.front();
  for (const Eigen::Vector2d& p : shown) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo -= Eigen::Vector2d::Constant(context_m), hi += Eigen::Vector2d::Constant(context_m);
  CropView v;
  v.centre = 0.5 * (lo + hi);
  v.m_per_px = std::max((hi.x() - lo.x()) / size.width(), (hi.y() - lo.y()) / size.height());
  v.size = size;
  return v;
}

// map_server's shades: free white, occupied black, unknown grey, outside
// the grid a light panel colour.
void PaintGrid(QImage& image, const OccupancyGrid& grid, const CropView& v) {
  for (int py = 0; py < image.height(); ++py) {
    auto* row = reinterpret_cast<QRgb*>(image.scanLine(py));
    for (int px = 0; px < image.width(); ++px) {
      const std::optional<Eigen::Vector2i> cell = grid.WorldToCell(v.ToMap(px, py));
      if (!cell) {
        row[px] = qRgb(224, 228, 232);
        continue;
      }
      const int value = grid.At(cell->x(), cell->y());
      const int shade = value < 0 ? 160 : 255 - value * 255 / 100;
      row[px] = qRgb(shade, shade, shade);
    }
  }
}

void PoseGlyph(QPainter& p, const CropView& v, const Pose2& pose, const QColor& colour) {
  const QPointF c = v.ToPx(pose.translation());
  const double r = 6.0, len = 16.0;
  p.setPen(QPen(colour, 2.5));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(c, r, r);
  p.drawLine(c, c + QPointF(len * std::cos(pose.yaw()), -len * std::sin(pose.yaw())));
}

}  // namespace

QImage RelocMapCrop(const OccupancyGrid& grid, const RelocAttempt& a, const std::optional<Pose2>& truth, QSize size,
                    double context_m) {
  if (grid.empty() || size.isEmpty()) return {};
  const CropView v = FitView(a, truth, size, context_m);
  QImage image(size, QImage::Format_RGB32);
  PaintGrid(image, grid, v);
  QPainter p(&image);
  p.setRenderHint(QPainter::Antialiasing);
  for (std::size_t r = a.candidates.size(); r-- > 0;) {  // rank 1 drawn last, on top
    const RelocCandidate& c = a.candidates[r];
    const QPointF k = v.ToPx(c.keyframe.pose.translation());
    p.setPen(QPen(QColor(214, 39, 40), 2.0));
    p.drawLine(k, v.ToPx(c.pose.translation()));
    p.setPen(QPen(Qt::white, 1.0));
    p.setBrush(QColor(44, 160, 44));
    p.drawEllipse(k, 9.0, 9.0);
    p.drawText(QRectF(k.x() - 9, k.y() - 9, 18, 18), Qt::AlignCenter, QString::number(r + 1));
  }
  if (truth) PoseGlyph(p, v, *truth, QColor(0x20, 0x20, 0x20));
  if (a.current) PoseGlyph(p, v, *a.current, QColor(0xff, 0x7f, 0x0e));
  if (!a.candidates.empty()) PoseGlyph(p, v, a.candidates.front().pose, QColor(0x1f, 0x77, 0xb4));
  p.setPen(QPen(QColor(80, 80, 80), 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRect(image.rect().adjusted(0, 0, -1, -1));
  const double bar_m = std::pow(10.0, std::floor(std::log10(v.m_per_px * size.width() / 4.0)));
  const QPointF o(10, size.height() - 12);
  p.setPen(QPen(Qt::black, 2.0));
  p.drawLine(o, o + QPointF(bar_m / v.m_per_px, 0));
  p.drawText(o + QPointF(0, -5), QStringLiteral("%1 m").arg(bar_m));
  return image;
}

}  // namespace locstudio
