// The main window on the fast-textureless project cut to 12 s, with only
// the visual pipelines (under Xvfb): the camera dock draws the features the
// selected visual run saw in the frame at the cursor, with its counts, and
// the timeline's health lane shows where its tracking failed (the white
// walls and the blur of the RGB-TOF paper's failure case), the cursor
// inside such a stretch saying so. With LOCSTUDIO_SCREENSHOT_DIR set, a grab
// of the window.

#include <gtest/gtest.h>

#include <filesystem>

#include <QApplication>
#include <QTest>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "engine/pipeline/runner.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/timeline_widget.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

TEST(StudioVisualTest, CameraDockAndHealthLaneFollowTheVisualRun) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "fast";
  fs::copy(fs::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/fast-textureless", dir);
  testing::WriteText((dir / "project.yaml").string(),
                     "schema_version: 1\nname: fast-cut\ninput:\n  simulate: scenario.yaml\n"
                     "  set: [scenario.duration=12]\nmap:\n  file: map.yaml\npipelines:\n"
                     "  - {name: vo, pipeline: vo, seed: 1, init: gt}\n"
                     "  - {name: vio_ekf, pipeline: vio_ekf, seed: 1, init: gt}\n");
  StudioWindow window(QString::fromStdString(tmp.File("recovery")));
  ASSERT_TRUE(testing::ShowAndOpen(&window, dir.string(), 2));

  // The dock follows a visual run; its features were kept for every frame.
  const RunRecord* vo = nullptr;
  for (int row = 0; row < window.runsModel()->rowCount(); ++row) {
    const RunRecord* r = window.runsModel()->runAt(row);
    ASSERT_TRUE(r->result != nullptr) << r->pipeline << ": " << r->error;
    EXPECT_EQ(r->result->features.size(), r->result->diagnostics.size()) << r->pipeline;
    if (r->pipeline == "vo") vo = r;
  }
  ASSERT_NE(vo, nullptr);

  // A frame that tracked and one that failed, by the run's diagnostics.
  Timestamp tracked = -1, failed = -1;
  for (const StepDiagnostics& d : vo->result->diagnostics) {
    if (!d.tracking_failed && d.inliers > 30 && tracked < 0 && d.stamp > 0) tracked = d.stamp;
    if (d.tracking_failed && failed < 0) failed = d.stamp;
  }
  ASSERT_GE(tracked, 0);
  ASSERT_GE(failed, 0) << "no failed frame on the white walls";

  HealthLane* lane = window.timeline()->healthLane();
  EXPECT_FALSE(lane->failureSpans().empty());

  CameraPanel* camera = window.cameraPanel();
  window.timeline()->setCursor(tracked);
  QTest::qWait(50);
  ASSERT_TRUE(camera->showsImage());
  ASSERT_NE(camera->shownFeatures(), nullptr);
  int inliers = 0;
  for (const FeatureMark& m : camera->shownFeatures()->marks) inliers += m.state == FeatureMark::State::kInlier;
  EXPECT_GT(inliers, 10);
  EXPECT_TRUE(camera->caption().contains("inliers")) << camera->caption().toStdString();
  const QString dir_env = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR");
  if (!dir_env.isEmpty()) {
    EXPECT_TRUE(window.grab().save(dir_env + "/visual_tracked.png"));
  }

  window.timeline()->setCursor(failed);
  QTest::qWait(50);
  EXPECT_TRUE(camera->caption().contains("tracking failed")) << camera->caption().toStdString();
  if (!dir_env.isEmpty()) {
    EXPECT_TRUE(window.grab().save(dir_env + "/visual_failed.png"));
  }
}

}  // namespace
}  // namespace locstudio
