// The camera dock's feature overlay and the timeline's health lane, on real
// widgets: a run's FrameFeatures are drawn over the frame at the cursor
// (inliers green, matches yellow, detections grey, the caption with the
// counts), and the run's tracking failures paint red spans on the lane.

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QImage>
#include <QPixmap>

#include "engine/pipeline/runner.h"
#include "engine/sensors/sensor_log.h"
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/timeline_widget.h"

namespace locstudio {
namespace {

constexpr Timestamp kSecond = 1'000'000'000;

Image Grey(int w, int h, std::uint8_t level) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = 3;
  im.data.assign(static_cast<std::size_t>(w * h * 3), level);
  return im;
}

SensorLog TwoFrames() {
  SensorLog log;
  log.has_camera = true;
  for (int i = 0; i < 2; ++i) {
    RgbdFrame f;
    f.stamp = (i + 1) * kSecond;
    f.depth_stamp = f.stamp;
    f.SetRgb(Grey(320, 240, 40));
    log.Add(SensorEvent(std::move(f)));
  }
  return log;
}

RunResult VisualRun() {
  RunResult run;
  FrameFeatures f;
  f.stamp = 2 * kSecond;
  f.width = 320;
  f.height = 240;
  f.marks.push_back({80.0f, 60.0f, 70.0f, 60.0f, FeatureMark::State::kInlier});
  f.marks.push_back({240.0f, 180.0f, 230.0f, 170.0f, FeatureMark::State::kMatched});
  f.marks.push_back({160.0f, 120.0f, std::nanf(""), std::nanf(""), FeatureMark::State::kDetected});
  run.features.push_back(f);
  for (int i = 1; i <= 2; ++i) {
    StepDiagnostics d;
    d.stamp = i * kSecond;
    d.features = 3;
    d.matches = 2;
    d.inliers = 1;
    d.ransac_iterations = 17;
    d.tracking_failed = i == 1;
    run.diagnostics.push_back(d);
  }
  return run;
}

// Pixels of the panel's pixmap near (x, y) of the 320 x 240 frame whose
// colour is dominated by `channel` (0 red, 1 green).
int ColouredNear(const QLabel& label, double x, double y, int channel) {
  const QImage im = label.pixmap().toImage().convertToFormat(QImage::Format_RGB32);
  const double s = im.width() / 320.0;
  int n = 0;
  for (int dy = -6; dy <= 6; ++dy) {
    for (int dx = -6; dx <= 6; ++dx) {
      const int px = static_cast<int>(x * s) + dx, py = static_cast<int>(y * s) + dy;
      if (px < 0 || py < 0 || px >= im.width() || py >= im.height()) continue;
      const QColor c = im.pixelColor(px, py);
      const int v = channel == 0 ? c.red() : c.green();
      n += v > 150 && c.blue() < 140 ? 1 : 0;
    }
  }
  return n;
}

TEST(VisualHealthTest, CameraDockDrawsTheRunsFeaturesAtTheCursor) {
  const SensorLog log = TwoFrames();
  const RunResult run = VisualRun();
  CameraPanel panel;
  panel.resize(640, 480);
  panel.setLog(&log);
  panel.setRun(&run, "vo #1");
  panel.setCursor(2 * kSecond);
  ASSERT_TRUE(panel.showsImage());
  ASSERT_NE(panel.shownFeatures(), nullptr);
  EXPECT_EQ(panel.shownFeatures()->marks.size(), 3u);
  EXPECT_TRUE(panel.caption().contains("3 features")) << panel.caption().toStdString();
  EXPECT_TRUE(panel.caption().contains("1 inliers"));
  EXPECT_TRUE(panel.caption().contains("17 RANSAC"));
  EXPECT_FALSE(panel.caption().contains("failed"));
  EXPECT_GT(ColouredNear(panel, 80, 60, 1), 3);   // the inlier's green ring
  EXPECT_EQ(ColouredNear(panel, 160, 60, 1), 0);  // nothing drawn where no feature is

  // The first frame: a failed step, no features kept for it.
  panel.setCursor(kSecond + kSecond / 2);
  EXPECT_EQ(panel.shownStamp(), kSecond);
  EXPECT_EQ(panel.shownFeatures(), nullptr);
  EXPECT_TRUE(panel.caption().contains("tracking failed")) << panel.caption().toStdString();

  // No run: the plain image.
  panel.setRun(nullptr);
  EXPECT_TRUE(panel.caption().isEmpty());
  EXPECT_TRUE(panel.showsImage());
}

TEST(VisualHealthTest, HealthLanePaintsTrackingFailuresAndNis) {
  std::vector<StepDiagnostics> steps;
  for (int i = 0; i < 100; ++i) {
    StepDiagnostics d;
    d.stamp = i * kSecond / 10;
    d.tracking_failed = i >= 40 && i < 60;
    d.nis = 2.0 + (i % 7);
    steps.push_back(d);
  }
  TimelineWidget timeline;
  timeline.resize(800, 50);
  timeline.setRange(0, 10 * kSecond);
  HealthLane* lane = timeline.healthLane();
  lane->setHealth(steps, "vio_ekf #2");
  ASSERT_EQ(lane->failureSpans().size(), 1u);
  EXPECT_EQ(lane->failureSpans()[0].first, 4 * kSecond);
  EXPECT_EQ(lane->failureSpans()[0].second, 6 * kSecond);  // until the next good step
  EXPECT_EQ(lane->nis().size(), 100u);
  EXPECT_TRUE(lane->toolTip().contains("1 tracking failures"));

  timeline.show();
  QCoreApplication::processEvents();
  QImage image(lane->size(), QImage::Format_RGB32);
  lane->render(&image);
  // Most of a column inside the failure span is red (the NIS line crosses
  // it); none of a column outside is.
  auto red_rows = [&](int x) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y) {
      const QColor c = image.pixelColor(x, y);
      n += c.red() > 180 && c.green() < 90 ? 1 : 0;
    }
    return n;
  };
  const int w = image.width();  // the timeline's layout decides it
  EXPECT_GE(red_rows(w / 2), image.height() - 4)
      << w << "x" << image.height() << " " << image.pixelColor(w / 2, 2).name().toStdString();
  EXPECT_EQ(red_rows(w / 8), 0);
  EXPECT_EQ(red_rows(w * 7 / 8), 0);
}

}  // namespace
}  // namespace locstudio
