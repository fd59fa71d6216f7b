// The timeline's crowd-aware lane and the camera dock's people boxes and
// optical-flow arrows, on real widgets with a hand-made run of the
// consensus filter: the lane's mode bands sit where the diagnostics switch
// mode, its caption says why (people, flow) and what each input's error
// was, and the timeline grows only while it shows such a run. With
// LOCSTUDIO_SCREENSHOT_DIR set, grabs of both.

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QImage>
#include <QPixmap>

#include "engine/core/trajectory.h"
#include "engine/pipeline/runner.h"
#include "engine/sensors/sensor_log.h"
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/consensus_lane.h"
#include "widgets/studio/timeline_widget.h"

namespace locstudio {
namespace {

constexpr Timestamp kSecond = 1'000'000'000;

// Ground truth along +x at 1 m/s for 10 s.
Trajectory GroundTruth() {
  Trajectory gt;
  for (int i = 0; i <= 100; ++i) gt.Add(i * kSecond / 10, Pose2(0.1 * i, 0.0, 0.0));
  return gt;
}

// 10 Hz steps: LiDAR mode before 4 s, visual from 4 s (four people in
// view) to 7 s, all three after (one person); the LiDAR odometry drifts
// 0.5 m sideways while the crowd is there, MCL is 0.2 m off, the VO 0.05 m;
// Eq. (6)'s correction at 5 s.
RunResult ConsensusRun() {
  RunResult run;
  for (int i = 0; i < 100; ++i) {
    StepDiagnostics d;
    d.stamp = i * kSecond / 10;
    const double x = 0.1 * i;
    const bool crowd = i >= 40 && i < 70;
    d.consensus_mode = i < 40 ? 0 : crowd ? 2 : 1;
    d.people = i < 40 ? 0 : crowd ? 4 : 1;
    d.flow_direction = 1;
    d.flow_velocity = 1.0;
    d.flow_corrected = i == 50;
    d.inputs[0] = {x, crowd ? 0.5 : 0.0, 0.0};
    d.inputs[1] = {x, 0.2, 0.0};
    d.inputs[2] = {x + 0.05, 0.0, 0.0};
    run.diagnostics.push_back(d);
    run.trajectory.Add(d.stamp, Pose2(x, 0.1, 0.0));
  }
  return run;
}

void Save(QWidget& w, const char* name) {
  const QString dir = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR");
  if (!dir.isEmpty()) {
    EXPECT_TRUE(w.grab().save(dir + "/" + name));
  }
}

TEST(ConsensusLaneTest, BandsCaptionAndErrorsFollowTheRunsDiagnostics) {
  const Trajectory gt = GroundTruth();
  const RunResult run = ConsensusRun();
  const ConsensusTrack track = ConsensusTrack::Build(run, gt);
  ASSERT_EQ(track.steps.size(), 100u);
  ASSERT_EQ(track.modes.size(), 3u);
  EXPECT_EQ(track.modes[0].mode, 0);
  EXPECT_EQ(track.modes[1].mode, 2);
  EXPECT_EQ(track.modes[1].from, 4 * kSecond);
  EXPECT_EQ(track.modes[1].to, 7 * kSecond);  // to the next mode's first step
  EXPECT_EQ(track.modes[2].mode, 1);
  EXPECT_EQ(track.max_people, 4);
  const ConsensusTrack::Step* s = track.StepAt(5 * kSecond + kSecond / 20);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->stamp, 5 * kSecond);
  EXPECT_NEAR(*s->error_m[0], 0.5, 1e-9);   // LOE
  EXPECT_NEAR(*s->error_m[1], 0.2, 1e-9);   // PL
  EXPECT_NEAR(*s->error_m[2], 0.05, 1e-9);  // VOE
  EXPECT_NEAR(*s->error_m[3], 0.1, 1e-9);   // the filter's output
  EXPECT_GT(track.error_top_m, 0.5);        // 1.2 x the 95th percentile

  TimelineWidget timeline;
  timeline.resize(900, 90);
  timeline.setRange(0, 10 * kSecond);
  EXPECT_EQ(timeline.maximumHeight(), 40);
  timeline.setConsensusRun(&run, gt, "vacf #3");
  ConsensusLane* lane = timeline.consensusLane();
  EXPECT_TRUE(lane->isVisibleTo(&timeline));
  EXPECT_GT(timeline.maximumHeight(), 80);
  const QString caption = lane->captionAt(5 * kSecond);
  for (const char* part : {"vacf #3", "5.0 s", "visual (VOE)", "4 people", "flow forward 1.00 m/s", "corrected",
                           "LOE 0.50 m", "PL 0.20 m", "VOE 0.05 m", "output 0.10 m"}) {
    EXPECT_TRUE(caption.contains(part)) << part << " in " << caption.toStdString();
  }
  EXPECT_TRUE(lane->captionAt(2 * kSecond).contains("LiDAR (LOE + PL)"));
  timeline.setCursor(8 * kSecond);
  EXPECT_TRUE(lane->toolTip().contains("all (LOE + PL + VOE)")) << lane->toolTip().toStdString();

  timeline.show();
  QCoreApplication::processEvents();
  Save(timeline, "consensus_lane.png");
  if (const QString dir = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR"); !dir.isEmpty()) {  // 3x, to look at
    const QPixmap grab = lane->grab();
    EXPECT_TRUE(grab.scaled(grab.size() * 3).save(dir + "/consensus_lane_zoom.png"));
  }
  QImage image(lane->size(), QImage::Format_RGB32);
  lane->render(&image);
  const int w = image.width();
  // The mode band (top rows): blue in the LiDAR stretch, green in the visual one.
  const QColor lidar = image.pixelColor(w / 5, 2), visual = image.pixelColor(w * 55 / 100, 2);
  EXPECT_GT(lidar.blue(), lidar.green() + 40) << lidar.name().toStdString();
  EXPECT_GT(visual.green(), visual.blue() + 40) << visual.name().toStdString();
  // The LOE's error line (blue) is higher in the crowd than before it.
  auto top_of = [&](int x, auto pred) {
    for (int y = 13; y < image.height(); ++y) {
      if (pred(image.pixelColor(x, y))) return y;
    }
    return image.height();
  };
  const auto loe = [](const QColor& c) {
    return c.blue() > 140 && c.blue() > c.red() + 60 && c.blue() > c.green() + 40;  // antialiased too
  };
  EXPECT_LT(top_of(w * 55 / 100, loe) + 5, top_of(w / 5, loe));

  // A run without consensus modes hides the lane and the timeline is slim again.
  RunResult plain;
  plain.diagnostics.resize(3);
  timeline.setConsensusRun(&plain, gt, "amcl #1");
  EXPECT_FALSE(lane->isVisibleTo(&timeline));
  EXPECT_EQ(timeline.maximumHeight(), 40);
}

TEST(ConsensusLaneTest, CameraDockDrawsPeopleBoxesAndFlowArrows) {
  SensorLog log;
  log.has_camera = true;
  RgbdFrame frame;
  frame.stamp = kSecond;
  frame.depth_stamp = frame.stamp;
  Image grey;
  grey.width = 320;
  grey.height = 240;
  grey.channels = 3;
  grey.data.assign(320 * 240 * 3, 40);
  frame.SetRgb(grey);
  log.Add(SensorEvent(std::move(frame)));
  RunResult run = ConsensusRun();
  FrameFeatures f;
  f.stamp = kSecond;
  f.width = 320;
  f.height = 240;
  f.detections.push_back({200.0f, 60.0f, 60.0f, 150.0f, 0.87f});
  f.flow.push_back({40.0f, 120.0f, -30.0f, 0.0f});
  f.flow.push_back({40.0f, 180.0f, -30.0f, 10.0f});
  run.features.push_back(f);
  run.diagnostics[10].people = 1;  // the step at 1 s
  CameraPanel panel;
  panel.resize(640, 480);
  panel.setLog(&log);
  panel.setRun(&run, "vacf #3");
  panel.setCursor(kSecond);
  ASSERT_TRUE(panel.showsImage());
  ASSERT_NE(panel.shownFeatures(), nullptr);
  EXPECT_TRUE(panel.caption().contains("1 people")) << panel.caption().toStdString();
  EXPECT_TRUE(panel.caption().contains("flow forward")) << panel.caption().toStdString();
  const QImage im = panel.pixmap().toImage().convertToFormat(QImage::Format_RGB32);
  const double s = im.width() / 320.0;
  auto at = [&](double x, double y) { return im.pixelColor(static_cast<int>(x * s), static_cast<int>(y * s)); };
  // The box's left edge (magenta) halfway down, nothing inside it.
  int magenta = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    const QColor c = im.pixelColor(static_cast<int>(200 * s) + dx, static_cast<int>(135 * s));
    magenta += c.red() > 200 && c.blue() > 150 && c.green() < 120 ? 1 : 0;
  }
  EXPECT_GE(magenta, 1);
  EXPECT_LT(at(230, 135).red(), 80);
  // The first arrow's shaft (cyan) from (40, 120) to (10, 120).
  const QColor shaft = at(25, 120);
  EXPECT_GT(shaft.blue(), shaft.red() + 80) << shaft.name().toStdString();
  EXPECT_GT(shaft.green(), shaft.red() + 70) << shaft.name().toStdString();
  EXPECT_LT(at(25, 150).blue(), 80);  // between the arrows: the image
  Save(panel, "camera_people_flow.png");
}

}  // namespace
}  // namespace locstudio
