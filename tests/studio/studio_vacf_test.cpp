// The main window on the dynamic corridor cut to 20 s with the camera on
// and one run of the visually adaptive consensus filter (`vacf`, MCL as its
// PL; under Xvfb): the timeline's crowd-aware lane shows that run, with the
// people count, the consensus mode and the flow direction of every step
// and each input's error against the ground truth; at a step with people
// in view the camera dock draws the detector's boxes and the flow's tracks
// and names the count and the direction. With LOCSTUDIO_SCREENSHOT_DIR set,
// a grab of the window at that step.

#include <gtest/gtest.h>

#include <filesystem>

#include <QApplication>
#include <QTest>

#include "app/gui/studio_window.h"
#include "engine/pipeline/runner.h"
#include "tests/studio/corridor_project.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/consensus_lane.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/timeline_widget.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

TEST(StudioVacfTest, ConsensusLaneAndCameraDockFollowTheVacfRun) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "corridor";
  ASSERT_TRUE(testing::CopyCorridorProject(dir, 20, /*camera=*/true));
  // Only the consensus filter's run: its inputs run inside it.
  std::string yaml = *ReadFileToString((dir / "project.yaml").string());
  yaml = yaml.substr(0, yaml.find("pipelines:")) +
         "pipelines:\n  - {name: vacf, pipeline: vacf, seed: 1, init: gt, params: {vacf: {pl: mcl}}}\n";
  testing::WriteText((dir / "project.yaml").string(), yaml);

  StudioWindow window(QString::fromStdString(tmp.File("recovery")));
  ASSERT_TRUE(testing::ShowAndOpen(&window, dir.string(), 1));
  const RunRecord* run = window.runsModel()->runAt(0);
  ASSERT_TRUE(run->result != nullptr) << run->error;

  // The lane holds the run's steps: people counted, a mode and a flow
  // direction per step, the filter's own error wherever ground truth is.
  ConsensusLane* lane = window.timeline()->consensusLane();
  ASSERT_NE(lane, nullptr);
  EXPECT_TRUE(lane->isVisible());
  const ConsensusTrack& track = lane->track();
  ASSERT_FALSE(track.empty());
  EXPECT_GT(track.max_people, 0) << "people walk the corridor from the start";
  std::size_t with_error = 0, with_flow = 0;
  const ConsensusTrack::Step* crowded = nullptr;
  for (const ConsensusTrack::Step& s : track.steps) {
    EXPECT_GE(s.mode, 0);
    with_error += s.error_m[3].has_value() ? 1 : 0;
    with_flow += s.flow_direction >= 0 ? 1 : 0;
    if (crowded == nullptr && s.people > 0 && s.flow_direction >= 0) crowded = &s;
  }
  EXPECT_GT(with_error, track.steps.size() * 9 / 10);
  EXPECT_GT(with_flow, track.steps.size() / 2);
  ASSERT_NE(crowded, nullptr);

  // At a step with people in view, the dock draws the boxes and the tracks.
  window.timeline()->setCursor(crowded->stamp);
  QTest::qWait(50);
  CameraPanel* camera = window.cameraPanel();
  ASSERT_TRUE(camera->showsImage());
  // The run steps on the scans (10 Hz) and keeps the frame before each:
  // the dock shows that frame, with what the step found in it.
  ASSERT_NE(camera->shownFeatures(), nullptr) << camera->caption().toStdString();
  EXPECT_EQ(camera->shownStamp(), camera->shownFeatures()->stamp);
  EXPECT_LE(camera->shownStamp(), crowded->stamp);
  EXPECT_FALSE(camera->shownFeatures()->detections.empty());
  EXPECT_FALSE(camera->shownFeatures()->flow.empty());
  EXPECT_TRUE(camera->caption().contains("people")) << camera->caption().toStdString();
  EXPECT_TRUE(camera->caption().contains("flow")) << camera->caption().toStdString();
  if (const QString shots = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR"); !shots.isEmpty()) {
    EXPECT_TRUE(window.grab().save(shots + "/vacf_run.png"));
    EXPECT_TRUE(lane->grab().save(shots + "/vacf_lane.png"));
  }
}

}  // namespace
}  // namespace locstudio
