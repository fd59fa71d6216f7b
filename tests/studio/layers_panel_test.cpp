// LayersPanel's tool buttons carry the icons of resources/icons, compiled in
// as Qt resources: each one loads and draws something (not an empty or
// fully transparent pixmap).

#include <gtest/gtest.h>

#include <QIcon>
#include <QImage>
#include <QPixmap>
#include <QToolButton>

#include "widgets/studio/layers_panel.h"

namespace locstudio {
namespace {

int OpaquePixels(const QIcon& icon) {
  const QImage image = icon.pixmap(24, 24).toImage().convertToFormat(QImage::Format_ARGB32);
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) n += qAlpha(image.pixel(x, y)) > 128 ? 1 : 0;
  }
  return n;
}

TEST(LayersPanelTest, EveryToolButtonHasItsDrawnIcon) {
  LayersPanel panel;
  int tools = 0;
  for (QToolButton* b : panel.findChildren<QToolButton*>()) {
    if (!b->isCheckable()) continue;  // undo / redo
    ++tools;
    EXPECT_FALSE(b->icon().isNull()) << b->text().toStdString();
    EXPECT_GT(OpaquePixels(b->icon()), 24) << b->text().toStdString();
  }
  EXPECT_EQ(tools, 5);
  for (const char* name : {"pan", "brush", "line", "rect", "gt_point"}) {
    EXPECT_GT(OpaquePixels(QIcon(QString(":/icons/%1.svg").arg(name))), 24) << name;
  }
}

}  // namespace
}  // namespace locstudio
