// The relocalization explainer in the studio: the timeline's lane draws a
// marker per attempt of the shown relocalizing run (accepted green, refused
// grey) and a click on one opens the explainer dialog with the attempt's
// query image, its top keyframes, its candidates and its verdict. On the
// widgets with a synthetic attempt, and in the main window on an
// amcl_reloc run over an .lsmap of the static corridor with six keyframes
// (the trigger set to find the filter lost at every scan, so it attempts).

#include <gtest/gtest.h>

#include <QImage>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>

#include <cstdlib>
#include <filesystem>

#include "app/gui/studio_window.h"
#include "engine/pipeline/runner.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/studio/open_project.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/reloc_explainer.h"
#include "widgets/studio/reloc_lane.h"
#include "widgets/studio/reloc_map_crop.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/timeline_widget.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;
constexpr Timestamp kSecond = 1'000'000'000;

RelocAttempt Synthetic(const HybridMap& map, Timestamp stamp, bool accepted) {
  RelocAttempt a;
  a.stamp = stamp;
  a.trigger = "lost";
  for (std::size_t k = 0; k < 3; ++k) {
    a.observation.top.push_back(
        {k, map.keyframes[k].id, 0.2 + 0.1 * static_cast<double>(k), 0.9, map.keyframes[k].T_map_base.ToPose2()});
  }
  RelocCandidate c;
  c.keyframe = a.observation.top[0];
  c.pnp_matches = 30, c.pnp_inliers = 20, c.pnp_refined = true;
  c.scan = {55.0, 100, 60, 120};
  a.candidates = {c, c};
  a.candidates[1].scan.score = 20.0;
  a.judgement = {accepted, 0.4, accepted ? 1.5 : 0.2, true, false};
  a.current_scan = Scan2MapScore{10.0, 100, 20, 120};
  a.accepted = accepted;
  a.reason = accepted ? "d_pose 0.40 m <= T_pose 1.50 m" : "d_pose 0.40 m > T_pose 0.20 m";
  return a;
}

void SaveShot(QWidget* w, const char* name) {
  if (const char* dir = std::getenv("LOCSTUDIO_SCREENSHOT_DIR")) w->grab().save(QString(dir) + "/" + name);
}

TEST(RelocExplainerTest, LaneMarkersClickAndExplainerContent) {
  const HybridMap map = testing::SyntheticHybridMap(5, 4, 48);
  RunResult run;
  run.relocalizations = {Synthetic(map, 2 * kSecond, false), Synthetic(map, 6 * kSecond, true)};
  TimelineWidget timeline;
  timeline.resize(800, 60);
  timeline.setRange(0, 10 * kSecond);
  timeline.setRelocRun(&run, "amcl_reloc #1");
  timeline.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&timeline));
  RelocLane* lane = timeline.relocLane();
  ASSERT_TRUE(lane->isVisible());
  ASSERT_EQ(lane->markers().size(), 2u);
  EXPECT_FALSE(lane->markers()[0].accepted);
  EXPECT_TRUE(lane->markers()[1].accepted);
  // The accepted marker is green where it is drawn, the refused one grey.
  const QImage im = lane->grab().toImage();
  const QColor refused = im.pixelColor(static_cast<int>(lane->xOf(2 * kSecond)), lane->height() / 2);
  const QColor accepted = im.pixelColor(static_cast<int>(lane->xOf(6 * kSecond)), lane->height() / 2);
  EXPECT_GT(accepted.green(), accepted.red() + 60);
  EXPECT_NEAR(refused.red(), refused.green(), 10);
  EXPECT_GT(refused.red(), 120);
  QSignalSpy clicked(&timeline, &TimelineWidget::relocAttemptClicked);
  QTest::mouseClick(lane, Qt::LeftButton, {}, QPoint(static_cast<int>(lane->xOf(6 * kSecond)), lane->height() / 2));
  ASSERT_EQ(clicked.count(), 1);
  EXPECT_EQ(clicked.at(0).at(0).toInt(), 1);
  QTest::mouseClick(lane, Qt::LeftButton, {}, QPoint(lane->width() / 2, lane->height() / 2));  // no marker there
  EXPECT_EQ(clicked.count(), 1);
  timeline.setRelocRun(nullptr, {});
  EXPECT_FALSE(lane->isVisible());

  RelocExplainer explainer;
  Image query;
  query.width = 64, query.height = 48, query.channels = 3;
  query.data.assign(64 * 48 * 3, 128);
  explainer.setAttempt(run.relocalizations[0], 0, "amcl_reloc #1", 0, &map, query);
  EXPECT_EQ(explainer.verdictText(), "refused: d_pose 0.40 m > T_pose 0.20 m");
  EXPECT_TRUE(explainer.judgementText().contains("d_pose 0.40 m against T_pose 0.20 m"))
      << explainer.judgementText().toStdString();
  EXPECT_TRUE(explainer.showsQueryImage());
  EXPECT_EQ(explainer.thumbnailCount(), 3);
  ASSERT_EQ(explainer.candidates()->rowCount(), 2);
  EXPECT_TRUE(explainer.candidates()->item(0, 4)->text().startsWith("55.0"));
  explainer.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&explainer));
  SaveShot(&explainer, "reloc_explainer_synthetic.png");
  explainer.setAttempt(run.relocalizations[1], 1, "amcl_reloc #1", 0, nullptr, std::nullopt);
  EXPECT_FALSE(explainer.showsQueryImage());
  EXPECT_EQ(explainer.thumbnailCount(), 0);
  EXPECT_TRUE(explainer.verdictText().startsWith("accepted: d_pose 0.40"));
  RelocAttempt worded = run.relocalizations[0];
  worded.reason = "refused: the scan fits the current pose better (0.50 against 0.30)";
  explainer.setAttempt(worded, 0, "amcl_reloc #1", 0, &map, std::nullopt);
  EXPECT_EQ(explainer.verdictText().toStdString(), worded.reason);  // said once
  EXPECT_FALSE(explainer.showsMapCrop());                           // no grid given
  // Refused for d_nrs <= l_nrs: Eq. 5 never compared distances, and says so.
  RelocAttempt dissimilar = run.relocalizations[0];
  dissimilar.judgement = {false, 0.0, 0.0, false, true};
  OccupancyGrid grid(200, 200, 0.05, Pose2(-5.0, -5.0, 0.0), 0);
  explainer.setAttempt(dissimilar, 0, "amcl_reloc #1", 0, &map, std::nullopt, &grid, Pose2(1.0, 1.0, 0.0));
  EXPECT_TRUE(explainer.judgementText().contains("refused before the distance test"))
      << explainer.judgementText().toStdString();
  EXPECT_FALSE(explainer.judgementText().contains("no current pose"));
  EXPECT_TRUE(explainer.showsMapCrop());
}

// The dialog's map crop: centred on the poses it shows, the rank-1 cluster
// centre a green disc there, free cells white, the truth's glyph black.
TEST(RelocExplainerTest, MapCropDrawsTheClustersOnTheGrid) {
  OccupancyGrid grid(200, 200, 0.05, Pose2(-5.0, -5.0, 0.0), 0);  // 10 m x 10 m, all free
  RelocAttempt a;
  RelocCandidate c;
  c.keyframe.pose = Pose2(2.0, 3.0, 0.0);
  c.pose = Pose2(2.0, 3.0, 0.0);
  a.candidates = {c};
  const QSize size(400, 300);
  const QImage crop = RelocMapCrop(grid, a, std::nullopt, size);
  ASSERT_FALSE(crop.isNull());
  ASSERT_EQ(crop.size(), size);
  // 3 m margin each side: 6 m over 300 px at most -> 0.02 m per px; (2, 3) at the centre.
  const QColor disc = crop.pixelColor(200 - 8, 150);
  EXPECT_GT(disc.green(), 120);
  EXPECT_LT(disc.red(), 80);
  const QColor free_cell = crop.pixelColor(200 + 60, 150 + 60);  // (3.2, 1.8) m: free
  EXPECT_EQ(free_cell, QColor(255, 255, 255));
  // The truth at (2, 1.6) heading up: the box spans y -1.4..6 m (7.4 m over
  // 300 px, 0.0247 m/px, centre y 2.3), the truth at pixel (200, 178.4) and
  // its heading line black through (200, 170).
  const QImage with_truth = RelocMapCrop(grid, a, Pose2(2.0, 1.6, M_PI / 2), size);
  EXPECT_LT(with_truth.pixelColor(200, 170).lightness(), 60);
  EXPECT_EQ(crop.pixelColor(200, 170), QColor(255, 255, 255));  // without it: free
  EXPECT_TRUE(RelocMapCrop(OccupancyGrid(), a, std::nullopt, size).isNull());
}

std::string ProjectText(const std::string& map, const std::string& pipelines) {
  const std::string scenario =
      (fs::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/static-corridor/scenario.yaml").string();
  return "name: reloc\ninput:\n  simulate: " + scenario +
         "\n  set: [scenario.duration=4, lidar.beams=120, camera.rate=4, camera.width=160, camera.height=120, "
         "camera.fx=131, camera.fy=131]\nmap: {" +
         map + "}\npipelines:\n" + pipelines;
}

// dir/map.lsmap: the corridor's grid with six synthetic keyframes on its ground truth.
void WriteCorridorLsmap(const testing::TempDir& dir) {
  auto p = Project::Parse(ProjectText("build: ground_truth", "  - {name: amcl, pipeline: amcl}\n"),
                          dir.File("built.yaml"), *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  auto built = Session::Open(*p, testing::Registry());
  ASSERT_TRUE(built.ok()) << built.status().ToString();
  HybridMap map = testing::SyntheticHybridMap(11, 6, 48);
  map.grids.clear();
  map.grids.emplace(kLocalizationGrid, *(*built)->map());
  map.annotations = {};
  map.octomap_bt.reset();
  const Trajectory& gt = (*built)->ground_truth();
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
    map.keyframes[i].T_map_base = *gt.At(gt[0].stamp + SecondsToStamp(0.6 * static_cast<double>(i)));
  }
  ASSERT_TRUE(WriteLsmap(dir.File("map.lsmap"), map).ok());
}

TEST(RelocExplainerTest, MainWindowOpensTheExplainerFromTheTimeline) {
  testing::TempDir dir;
  WriteCorridorLsmap(dir);
  const std::string project = dir.File("project.yaml");
  testing::WriteText(project, ProjectText("file: map.lsmap",
                                          "  - {name: reloc, pipeline: amcl_reloc, seed: 2, params: {amcl: "
                                          "{max_particles: 200, min_particles: 100}, reloc: {max_spread: 0.01}}}\n"));
  StudioWindow window;
  ASSERT_TRUE(testing::ShowAndOpen(&window, project, 1));
  RelocLane* lane = window.timeline()->relocLane();
  ASSERT_EQ(window.runsModel()->runs().size(), 1u);
  const RunRecord& record = *window.runsModel()->runs().front();
  ASSERT_TRUE(record.result) << record.error;
  ASSERT_FALSE(record.result->relocalizations.empty()) << "no relocalization attempts in the run";
  ASSERT_TRUE(lane->isVisible());
  ASSERT_FALSE(lane->markers().empty());
  const RelocLane::Marker m = lane->markers().front();
  QTest::mouseClick(lane, Qt::LeftButton, {}, QPoint(static_cast<int>(lane->xOf(m.stamp)), lane->height() / 2));
  RelocExplainer* explainer = window.relocExplainer();
  ASSERT_NE(explainer, nullptr);
  EXPECT_TRUE(explainer->isVisible());
  EXPECT_EQ(explainer->index(), lane->attemptAt(lane->xOf(m.stamp)));
  EXPECT_FALSE(explainer->attempt().reason.empty());
  EXPECT_TRUE(explainer->verdictText().contains(QString::fromStdString(explainer->attempt().reason)));
  EXPECT_TRUE(explainer->verdictText().startsWith(m.accepted ? "accepted" : "refused"));
  EXPECT_TRUE(explainer->showsQueryImage());
  EXPECT_TRUE(explainer->showsMapCrop());
  EXPECT_GT(explainer->thumbnailCount(), 0);
  EXPECT_EQ(explainer->candidates()->rowCount(), static_cast<int>(explainer->attempt().candidates.size()));
  EXPECT_EQ(window.timeline()->cursor(), m.stamp);  // the cursor moved to the attempt
  SaveShot(&window, "reloc_window.png");
  SaveShot(explainer, "reloc_explainer.png");
}

}  // namespace
}  // namespace locstudio
