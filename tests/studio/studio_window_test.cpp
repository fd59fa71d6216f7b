// The real main window on a copy of the dynamic-corridor example project
// (under Xvfb: the map view is a QOpenGLWidget). Each step runs the event
// loop with a 5 ms heartbeat and checks the GUI thread never stalls for
// more than 100 ms: opening, placing GT points (the RMSE table changes),
// painting a wall with undo/redo/save/reopen, and a parameter change that
// re-runs the pipelines in the background. The bound is on the GUI
// thread's CPU time between two beats (see event_loop_watch.h); the wall
// time gap is printed beside it.

#include <gtest/gtest.h>
#include <QAbstractButton>
#include <QApplication>
#include <QTimer>
#include <QMessageBox>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>
#include <QTableView>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "tests/studio/corridor_project.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/gt_points_panel.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;
constexpr double kMaxGapMs = testing::kGuiBlockedMs;

class StudioWindowTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    ASSERT_TRUE(testing::CopyCorridorProject(tmp_->path() / "dynamic-corridor", 30));
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
    QTest::qWait(500);  // the first frame (GL context, shaders, glyphs) is start-up, not an interaction
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }
  static QString ProjectPath() { return QString::fromStdString(tmp_->File("dynamic-corridor")); }

  // Opens and waits for the initial runs; returns the largest event-loop gap.
  static double OpenAndWait(double* wall_gap = nullptr) {
    testing::EventLoopWatch watch;
    watch.Start();
    const testing::OpenOutcome opened = testing::OpenAndWait(
        window_, [] { window_->openProject(ProjectPath()); }, 60000);
    EXPECT_TRUE(opened.finished);
    EXPECT_TRUE(opened.ok) << window_->lastError().toStdString();
    EXPECT_TRUE(testing::WaitForRuns(window_, 0, 60000));
    QTest::qWait(50);
    const double gap = watch.Stop();
    if (wall_gap) *wall_gap = watch.max_wall_gap_ms();
    return gap;
  }

  static QString RmseCell(int row, int column) {
    const QTableWidgetItem* item = window_->gtPanel()->rmseTable()->item(row, column);
    return item ? item->text() : QString();
  }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
};

testing::TempDir* StudioWindowTest::tmp_ = nullptr;
StudioWindow* StudioWindowTest::window_ = nullptr;

TEST_F(StudioWindowTest, OpensTheExampleProjectAndRunsThePipelinesWithoutBlocking) {
  double wall = 0;
  const double gap = OpenAndWait(&wall);
  ASSERT_TRUE(window_->hasProject());
  EXPECT_EQ(window_->workspace()->name, "dynamic-corridor");
  EXPECT_FALSE(window_->workspace()->project_file.empty()) << "opened through project.yaml";
  // The project's pipelines run on open, by their names, with the project's seeds.
  std::vector<std::string> ran;
  for (const auto& r : window_->runsModel()->runs()) {
    ran.push_back(r->pipeline);
    EXPECT_TRUE(std::isfinite(r->metrics.ate_rmse_m)) << r->pipeline;
    EXPECT_EQ(r->parameter_set, "project");
    EXPECT_EQ(r->seed, 1u);
  }
  std::vector<std::string> listed;
  for (const auto& spec : window_->workspace()->session->project().pipelines) listed.push_back(spec.name);
  std::sort(ran.begin(), ran.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_GE(listed.size(), 4u);
  EXPECT_EQ(ran, listed);
  RecordProperty("open_max_gap_ms", std::to_string(gap));
  std::printf("open + initial runs: largest event-loop gap %.1f ms CPU (%.1f ms wall)\n", gap, wall);
  EXPECT_LT(gap, kMaxGapMs);
}

TEST_F(StudioWindowTest, PlacingGtPointsOnTheMapChangesTheRmseTable) {
  ASSERT_TRUE(window_->hasProject());
  const Workspace& ws = *window_->workspace();
  const int n0 = window_->gtModel()->rowCount();  // the project samples some from the ground truth
  const QString n = QString::number(n0 + 1), m = QString::number(n0 + 2);
  testing::EventLoopWatch watch;
  watch.Start();
  window_->gtPanel()->placeButton()->click();
  ASSERT_EQ(window_->mapView()->tool(), MapView::Tool::kPlaceGtPoint);
  const Timestamp t = ws.StartStamp() + SecondsToStamp(12.0);
  window_->timeline()->setCursor(t);
  const Eigen::Vector2d truth = ws.ground_truth().At(t)->translation().head<2>();
  QTest::mouseClick(window_->mapView(), Qt::LeftButton, {}, window_->mapView()->toWidget(truth).toPoint());
  ASSERT_EQ(window_->gtModel()->rowCount(), n0 + 1);
  EXPECT_EQ(RmseCell(0, 1), n + "/" + n);
  const QString rmse_one = RmseCell(0, 4);
  EXPECT_NE(rmse_one, "–");
  // A second point placed 1.5 m beside the truth raises the RMSE.
  const Timestamp t2 = ws.StartStamp() + SecondsToStamp(25.0);
  window_->timeline()->setCursor(t2);
  const Eigen::Vector2d off = ws.ground_truth().At(t2)->translation().head<2>() + Eigen::Vector2d(0.0, 1.5);
  QTest::mouseClick(window_->mapView(), Qt::LeftButton, {}, window_->mapView()->toWidget(off).toPoint());
  ASSERT_EQ(window_->gtModel()->rowCount(), n0 + 2);
  EXPECT_EQ(RmseCell(0, 1), m + "/" + m);
  EXPECT_GT(RmseCell(0, 4).toDouble(), rmse_one.toDouble());
  // The table shows the run's errors at the points as they are now: the new
  // point is about 1.5 m from the run's estimate (the run's own error aside).
  const QString shown = RmseCell(0, 0);  // "pipeline #id"
  const RunRecord* run = window_->runsModel()->runAt(window_->runsModel()->rowOfId(shown.section('#', 1).toInt()));
  ASSERT_NE(run, nullptr) << shown.toStdString();
  ASSERT_TRUE(run->gt_points.has_value());
  ASSERT_EQ(run->gt_points->points.size(), static_cast<std::size_t>(n0 + 2));
  const GtPointError& last = run->gt_points->points.back();
  EXPECT_GT(std::hypot(last.dx_m, last.dy_m), 1.0) << run->pipeline;
  EXPECT_EQ(RmseCell(0, 4).toStdString(), QString::number(run->gt_points->rmse_xy_m, 'f', 3).toStdString());
  QTest::qWait(30);
  const double gap = watch.Stop();
  window_->gtPanel()->placeButton()->click();
  RecordProperty("gt_points_max_gap_ms", std::to_string(gap));
  std::printf("placing GT points: largest event-loop gap %.1f ms CPU (%.1f ms wall)\n", gap, watch.max_wall_gap_ms());
  EXPECT_LT(gap, kMaxGapMs);
}

TEST_F(StudioWindowTest, PaintedWallUndoesRedoesAndSurvivesSaveAndReopen) {
  ASSERT_TRUE(window_->hasProject());
  MapView* view = window_->mapView();
  MapDocument* doc = window_->document();
  const OccupancyGrid original = window_->workspace()->map;
  const int gt_rows = window_->gtModel()->rowCount();
  const int commands = doc->undoStack()->count();  // the GT points placed before are on the same stack
  testing::EventLoopWatch watch;
  watch.Start();
  view->setTool(MapView::Tool::kBrush);
  view->setPaint(MapLayer::kMap, OccupancyGrid::kOccupied, 2);
  // A wall across corridor 1 at x = 30 m (the corridor is y in 0 .. 2.4).
  const QPoint a = view->toWidget({30.0, 0.3}).toPoint(), b = view->toWidget({30.0, 2.1}).toPoint();
  QTest::mousePress(view, Qt::LeftButton, {}, a);
  for (int i = 1; i <= 8; ++i) QTest::mouseMove(view, a + (b - a) * i / 8);
  QTest::mouseRelease(view, Qt::LeftButton, {}, b);
  const OccupancyGrid painted = window_->workspace()->map;
  ASSERT_EQ(doc->undoStack()->count(), commands + 1);
  const auto wall = ClampedCell(painted, {30.0, 1.2});
  EXPECT_EQ(painted.At(wall.x(), wall.y()), OccupancyGrid::kOccupied);
  EXPECT_NE(painted, original);
  doc->undoStack()->undo();
  EXPECT_EQ(window_->workspace()->map, original);
  doc->undoStack()->redo();
  EXPECT_EQ(window_->workspace()->map, painted);
  view->setTool(MapView::Tool::kPan);
  ASSERT_TRUE(window_->saveProject({}, StudioWindow::ProjectFileChange::kUpdate).ok());
  EXPECT_FALSE(doc->isModified());
  // One commit: the project file names and hashes the parts it was saved with.
  const std::string saved = *ReadFileToString(tmp_->File("dynamic-corridor/project.yaml"));
  EXPECT_NE(saved.find("file: map_edited.yaml"), std::string::npos) << saved;
  EXPECT_NE(saved.find("file_sha256:"), std::string::npos) << saved;
  const double edit_gap = watch.Stop();
  const double edit_wall = watch.max_wall_gap_ms();
  double reopen_wall = 0;
  const double reopen_gap = OpenAndWait(&reopen_wall);
  EXPECT_EQ(window_->workspace()->map, painted) << "the reopened map has the wall";
  EXPECT_EQ(window_->gtModel()->rowCount(), gt_rows) << "the GT points were saved with the project";
  std::printf("paint/undo/redo/save: largest gap %.1f ms CPU (%.1f wall); reopen: %.1f ms CPU (%.1f wall)\n", edit_gap,
              edit_wall, reopen_gap, reopen_wall);
  RecordProperty("edit_max_gap_ms", std::to_string(edit_gap));
  EXPECT_LT(edit_gap, kMaxGapMs);
  EXPECT_LT(reopen_gap, kMaxGapMs);
}

TEST_F(StudioWindowTest, ChangingAThresholdRerunsInTheBackgroundWithNewMetrics) {
  ASSERT_TRUE(window_->hasProject());
  ASSERT_TRUE(testing::WaitUntil([&] { return !window_->runManager()->isBusy(); }));
  RunsModel* runs = window_->runsModel();
  const int before = runs->rowCount();
  ParameterPanel* params = window_->parameterPanel();
  // Out of range: an inline message, nothing scheduled.
  EXPECT_FALSE(params->setValue("amcl", "amcl.laser_likelihood_max_dist", "-1").isEmpty());
  EXPECT_FALSE(window_->runManager()->isBusy());
  testing::EventLoopWatch watch;
  watch.Start();
  ASSERT_TRUE(params->setValue("amcl", "amcl.laser_likelihood_max_dist", "0.3").isEmpty());
  EXPECT_TRUE(window_->runManager()->isBusy());
  ASSERT_TRUE(testing::WaitUntil([&] { return runs->rowCount() >= before + 1 && !window_->runManager()->isBusy(); }));
  const double gap = watch.Stop();
  // Only the pipeline whose parameter changed re-runs; the others' runs stand.
  ASSERT_EQ(runs->rowCount(), before + 1);
  const RunRecord* fresh = nullptr;
  for (int row = before; row < runs->rowCount(); ++row) {
    if (runs->runAt(row)->pipeline == "amcl") fresh = runs->runAt(row);
  }
  ASSERT_NE(fresh, nullptr);
  const RunRecord* previous = runs->previousOf(runs->rowOfId(fresh->id));
  ASSERT_NE(previous, nullptr);
  EXPECT_EQ(fresh->assignments, (std::vector<std::string>{"amcl.laser_likelihood_max_dist=0.3"}));
  EXPECT_NE(fresh->metrics.ate_rmse_m, previous->metrics.ate_rmse_m);
  EXPECT_FALSE(
      runs->data(runs->index(runs->rowOfId(fresh->id), RunsModel::kAteDelta), Qt::DisplayRole).toString().isEmpty());
  std::printf("threshold change + re-run: largest event-loop gap %.1f ms CPU (%.1f wall) (ATE %.3f -> %.3f m)\n", gap,
              watch.max_wall_gap_ms(), previous->metrics.ate_rmse_m, fresh->metrics.ate_rmse_m);
  RecordProperty("rerun_max_gap_ms", std::to_string(gap));
  EXPECT_LT(gap, kMaxGapMs);
  // The edited value is an unsaved edit: back to the project's, so the
  // tests after this one open projects without the unsaved-edits question.
  EXPECT_TRUE(window_->isWindowModified());
  ASSERT_TRUE(params->loadSet("project"));
  EXPECT_FALSE(window_->hasUnsavedEdits());
}

TEST_F(StudioWindowTest, AFailedRunIsARowAndCancelSaysWhatItCancelled) {
  ASSERT_TRUE(window_->hasProject());
  ASSERT_TRUE(testing::WaitUntil([&] { return !window_->runManager()->isBusy(); }));
  RunsModel* runs = window_->runsModel();
  ParameterPanel* params = window_->parameterPanel();
  const int before = runs->rowCount();
  // Within max_particles' range, below min_particles: the panel flags it
  // and the run fails, as a row.
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "300").contains("must not exceed max_particles"));
  ASSERT_TRUE(testing::WaitUntil([&] { return runs->rowCount() == before + 1 && !window_->runManager()->isBusy(); }));
  const RunRecord* failed = runs->runAt(before);
  ASSERT_NE(failed, nullptr);
  EXPECT_EQ(failed->pipeline, "amcl");
  EXPECT_NE(failed->error.find("min_particles"), std::string::npos) << failed->error;
  EXPECT_EQ(runs->data(runs->index(before, RunsModel::kAte), Qt::DisplayRole).toString(), "failed");
  EXPECT_TRUE(window_->lastLogLine().contains("failed")) << window_->lastLogLine().toStdString();
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "2000").isEmpty());
  // Esc while it runs: the log names what was cancelled, the bars clear.
  ASSERT_TRUE(testing::WaitUntil([&] { return window_->runManager()->isBusy(); }, 5000));
  window_->runManager()->cancel();
  EXPECT_FALSE(window_->runManager()->isBusy());
  EXPECT_TRUE(window_->lastLogLine().contains("amcl")) << window_->lastLogLine().toStdString();
  EXPECT_TRUE(window_->lastLogLine().contains("cancelled")) << window_->lastLogLine().toStdString();
  EXPECT_FALSE(window_->findChild<QProgressBar*>()->isVisible());
  EXPECT_TRUE(window_->statusBar()->currentMessage().isEmpty());
  // The cancelled pipeline runs again on the next change, the others do not.
  const int rows = runs->rowCount();
  window_->rerun(false);
  ASSERT_TRUE(testing::WaitUntil([&] { return !window_->runManager()->isBusy(); }));
  ASSERT_EQ(runs->rowCount(), rows + 1);
  EXPECT_EQ(runs->runAt(rows)->pipeline, "amcl");
  EXPECT_TRUE(runs->runAt(rows)->error.empty());
}

TEST_F(StudioWindowTest, AMissingProjectGivesAClearMessageAndKeepsTheOpenOne) {
  ASSERT_TRUE(window_->hasProject());
  const testing::OpenOutcome opened = testing::OpenProject(window_, tmp_->File("no-such-project"), 60000);
  ASSERT_TRUE(opened.finished);
  EXPECT_FALSE(opened.ok);
  EXPECT_TRUE(window_->lastError().contains("no-such-project")) << window_->lastError().toStdString();
  EXPECT_TRUE(window_->hasProject());
  EXPECT_EQ(window_->workspace()->name, "dynamic-corridor");
}

TEST_F(StudioWindowTest, AMixedProjectIsRefusedNamingTheProjectFile) {
  ASSERT_TRUE(window_->hasProject());
  // The saved project (the paint test saved it) with another map pair
  // beside its project file: a save torn by hand.
  const fs::path mixed = tmp_->path() / "mixed";
  fs::copy(tmp_->path() / "dynamic-corridor", mixed, fs::copy_options::recursive);
  const std::string file = (mixed / "project.yaml").string();
  ASSERT_NE(ReadFileToString(file)->find("file_sha256:"), std::string::npos);
  OccupancyGrid other(20, 10, 0.1, Pose2(), OccupancyGrid::kFree);
  ASSERT_TRUE(WriteMapServerMap((mixed / "map_edited.yaml").string(), other).ok());
  auto ws = OpenWorkspace(mixed.string(), window_->workspace()->session->shared_registry());
  ASSERT_FALSE(ws.ok());
  EXPECT_NE(ws.status().message().find(file + ":"), std::string::npos) << ws.status().message();
  EXPECT_NE(ws.status().message().find("map.file 'map_edited.yaml' is not the file this project was saved with"),
            std::string::npos)
      << ws.status().message();
}

TEST_F(StudioWindowTest, AutosavedEditsAreRecoveredAfterARestart) {
  ASSERT_TRUE(window_->hasProject());
  MapDocument* doc = window_->document();
  const OccupancyGrid& map = window_->workspace()->map;
  doc->paint(MapLayer::kMap, RectCells(map, ClampedCell(map, {10.0, 0.5}), ClampedCell(map, {10.5, 1.0})),
             OccupancyGrid::kOccupied, "box");
  const OccupancyGrid edited = map;
  window_->autosaveNow();
  // A second window (as after a crash) offers and applies the recovery.
  StudioWindow second(QString::fromStdString(tmp_->File("recovery")));
  bool offered = false;
  ASSERT_TRUE(testing::OpenAndWait(
                  &second, [&] { offered = second.offerRecovery(/*ask=*/false); }, 60000)
                  .finished);
  ASSERT_TRUE(offered);
  ASSERT_TRUE(second.hasProject());
  EXPECT_EQ(second.workspace()->map, edited);
  EXPECT_TRUE(second.document()->isModified()) << "recovered edits are unsaved edits";
  EXPECT_EQ(second.gtModel()->rowCount(), window_->gtModel()->rowCount());
  ASSERT_TRUE(testing::WaitUntil([&] { return !second.runManager()->isBusy(); }));
  doc->undoStack()->undo();
}

TEST_F(StudioWindowTest, ACorruptOrMissingMapGivesAClearMessageAndKeepsTheUnsavedEdits) {
  ASSERT_TRUE(window_->hasProject());
  MapDocument* doc = window_->document();
  const OccupancyGrid& map = window_->workspace()->map;
  doc->paint(MapLayer::kMap, RectCells(map, ClampedCell(map, {20.0, 0.5}), ClampedCell(map, {20.5, 1.0})),
             OccupancyGrid::kOccupied, "box");
  ASSERT_TRUE(doc->isModified());
  const OccupancyGrid edited = map;
  // The project names its saved map (the earlier test saved it); two broken
  // copies: garbage in the map's image, and no image.
  const fs::path map_yaml = window_->workspace()->map_path;
  ASSERT_EQ(map_yaml.parent_path(), tmp_->path() / "dynamic-corridor") << map_yaml;
  std::string image;
  {
    std::ifstream in(map_yaml);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("image:", 0) == 0) image = line.substr(line.find_first_not_of(" ", 6));
    }
  }
  ASSERT_FALSE(image.empty());
  const fs::path corrupt = tmp_->path() / "corrupt-map", missing = tmp_->path() / "missing-map";
  fs::copy(tmp_->path() / "dynamic-corridor", corrupt, fs::copy_options::recursive);
  fs::copy(tmp_->path() / "dynamic-corridor", missing, fs::copy_options::recursive);
  testing::WriteText((corrupt / image).string(), "P5\n1294 660\n255\nnot the cells");
  fs::remove(missing / image);
  for (const fs::path& broken : {corrupt, missing}) {
    // The open first asks about the unsaved edits; "Discard" goes on with
    // the open, which then fails: the old project and its edits stay.
    bool asked = false;
    QTimer::singleShot(200, [&] {
      for (QWidget* w : QApplication::topLevelWidgets()) {
        auto* box = qobject_cast<QMessageBox*>(w);
        if (box == nullptr || !box->isVisible() || box->button(QMessageBox::Discard) == nullptr) continue;
        asked = true;
        box->button(QMessageBox::Discard)->click();
      }
    });
    const testing::OpenOutcome opened = testing::OpenProject(window_, broken.string(), 60000);
    ASSERT_TRUE(opened.finished) << broken;
    EXPECT_TRUE(asked) << "the unsaved edits were asked about";
    std::printf("%s: %s\n", broken.filename().c_str(), qPrintable(window_->lastError()));
    EXPECT_FALSE(opened.ok) << broken;
    EXPECT_TRUE(window_->lastError().contains(QString::fromStdString(image))) << window_->lastError().toStdString();
    EXPECT_EQ(window_->workspace()->name, "dynamic-corridor");
    EXPECT_TRUE(doc->isModified()) << broken;
    EXPECT_EQ(window_->workspace()->map, edited) << broken;
  }
  doc->undoStack()->undo();
}

}  // namespace
}  // namespace locstudio
