// The studio where no OpenGL context can be made (the offscreen and
// minimal platforms) and where there is no display at all:
// - the map view draws through the engine's OSMesa renderer, the same
//   picture as RenderToImage;
// - the real `locstudio` executable opens a project, runs it and saves a
//   screenshot without crashing (exit 0), on the offscreen and the minimal
//   platforms;
// - without a display it prints one line naming locstudio-batch and
//   xvfb-run and exits with 2.

#include <gtest/gtest.h>

#include <QImage>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTest>

#include <string>

#include "engine/render/render_to_image.h"
#include "tests/studio/test_scene.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/map_view.h"

namespace locstudio {
namespace {

constexpr const char* kScenario = R"(
scenario: {name: headless-box, seed: 5, duration: 15}
world:
  walls:
    - {box: [0, 0, 12, 3]}
    - {box: [4, 1.2, 4.6, 1.8]}
robot:
  speed: 0.8
  waypoints: [[1, 1.5], [3.5, 0.6], [5.1, 0.6], [10, 1.5], [10, 0.8]]  # around the pillar
lidar: {rate: 10, beams: 180, fov: 6.283185307179586, range_max: 15}
odometry: {rate: 50}
)";

struct Outcome {
  int exit_code = -1;
  bool crashed = false;
  std::string err;
};

// Runs the studio with `env` (DISPLAY, WAYLAND_DISPLAY and QT_QPA_PLATFORM
// removed first, then `set` applied) and waits for it.
Outcome RunStudio(const QStringList& args, const QStringList& set) {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) env.remove(name);
  for (const QString& kv : set) env.insert(kv.section('=', 0, 0), kv.section('=', 1));
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(QStringLiteral(LOCSTUDIO_GUI), args);
  Outcome o;
  if (!p.waitForFinished(240000)) {
    p.kill();
    p.waitForFinished();
    o.err = "timed out";
    return o;
  }
  o.crashed = p.exitStatus() == QProcess::CrashExit;
  o.exit_code = p.exitCode();
  o.err = p.readAllStandardError().toStdString();
  return o;
}

TEST(HeadlessStudio, MapViewWithoutGlDrawsThroughOsMesaTheSamePictureAsTheReports) {
  constexpr int kW = 400, kH = 240;
  const OccupancyGrid grid = TestGrid();
  RenderScene scene = TestScene(&grid);
  scene.view_2d = FitView2D(scene, kW, kH);
  auto osmesa = RenderToImage(scene, kW, kH);
  ASSERT_TRUE(osmesa.ok()) << osmesa.status().message();

  MapView view;
  ASSERT_EQ(view.canvasKind(), "software (OSMesa)") << "the offscreen platform has no OpenGL";
  view.setFixedSize(kW, kH);
  view.scene() = scene;
  view.show();
  const QImage grabbed = view.grabFramebuffer().convertToFormat(QImage::Format_RGB888);
  ASSERT_TRUE(view.renderError().isEmpty()) << view.renderError().toStdString();
  ASSERT_EQ(grabbed.width(), kW);
  ASSERT_EQ(grabbed.height(), kH);
  // The same renderer on the same kind of context: the same bytes.
  int differing = 0;
  for (int y = 0; y < kH; ++y) {
    const uchar* row = grabbed.constScanLine(y);
    for (int x = 0; x < kW * 3; ++x) {
      if (row[x] != osmesa->data[static_cast<std::size_t>(y * kW * 3 + x)]) ++differing;
    }
  }
  EXPECT_EQ(differing, 0);

  // The widget paints that image: a grab of the widget shows the walls.
  const QImage painted = view.grab().toImage().convertToFormat(QImage::Format_RGB888);
  ASSERT_EQ(painted.size(), QSize(kW, kH));
  EXPECT_EQ(painted, grabbed);
}

class StudioExecutable : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = dir_.File("scenario.yaml");
    testing::WriteText(scenario_, kScenario);
  }
  // Opens the box on `platform`, saves the window; returns the image.
  QImage Screenshot(const QString& platform) {
    const QString png = QString::fromStdString(dir_.File(platform.toStdString() + ".png"));
    const Outcome o = RunStudio({"--screenshot", png, QString::fromStdString(scenario_)},
                                {"QT_QPA_PLATFORM=" + platform, "LOCSTUDIO_SOURCE_DIR=" LOCSTUDIO_TEST_SOURCE_DIR});
    EXPECT_FALSE(o.crashed) << o.err;
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(o.err.find("Failed to create context"), std::string::npos) << o.err;
    return QImage(png);
  }
  testing::TempDir dir_;
  std::string scenario_;
};

// Pixels darker than the free-space grey: walls, trajectories, text.
int DarkPixels(const QImage& image) {
  int dark = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) dark += qGray(image.pixel(x, y)) < 80 ? 1 : 0;
  }
  return dark;
}

TEST_F(StudioExecutable, OnTheOffscreenPlatformItOpensRunsAndSavesTheWindow) {
  const QImage shot = Screenshot("offscreen");
  ASSERT_FALSE(shot.isNull());
  EXPECT_EQ(shot.size(), QSize(1280, 800));
  EXPECT_GT(DarkPixels(shot), 2000) << "the map's walls and the panels' text are drawn";
}

TEST_F(StudioExecutable, OnTheMinimalPlatformItDoesNotCrash) {
  const QImage shot = Screenshot("minimal");
  EXPECT_FALSE(shot.isNull());
}

TEST(HeadlessStudioNoDisplay, SaysWhereToGoInOneLineAndExitsWithTwo) {
  const Outcome o = RunStudio({}, {});
  EXPECT_FALSE(o.crashed);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("locstudio-batch"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("xvfb-run"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "one line: " << o.err;
}

}  // namespace
}  // namespace locstudio
