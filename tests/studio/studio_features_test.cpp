// The main window on a copy of the dynamic-corridor project shortened to
// 30 s with its RGB-D camera on (under Xvfb): the project's own pipeline
// parameters in the panel and the runs, named parameter sets saved beside
// the project and reloaded, seeds, undoable GT-point edits with dragging on
// the map, the mask saved with the project, and camera keyframes on the map.
// Every step runs the event-loop watch (largest GUI-thread gap < 100 ms).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QGuiApplication>
#include <QCheckBox>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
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
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/gt_points_panel.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "engine/project/parameter_sets.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;
constexpr double kMaxGapMs = testing::kGuiBlockedMs;

class StudioFeaturesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    const fs::path dir = tmp_->path() / "corridor";
    // The LiDAR pipelines with the camera on (its keyframes are a layer).
    ASSERT_TRUE(testing::CopyCorridorProject(dir, 30));
    auto text = ReadFileToString((dir / "project.yaml").string());
    ASSERT_TRUE(text.ok());
    std::string yaml = *text;
    const std::string from = ", camera.enabled=false";
    const auto at = yaml.find(from);
    ASSERT_NE(at, std::string::npos);
    yaml.erase(at, from.size());
    testing::WriteText((dir / "project.yaml").string(), yaml);
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
    QTest::qWait(500);
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }
  static std::string Dir() { return tmp_->File("corridor"); }

  static void Record(const char* what, testing::EventLoopWatch& watch) {
    const double gap = watch.Stop();
    std::printf("%s: largest event-loop gap %.1f ms CPU (%.1f ms wall)\n", what, gap, watch.max_wall_gap_ms());
    EXPECT_LT(gap, kMaxGapMs) << what;
  }

  // Opens (or reopens) the project and waits for the initial runs.
  static void Open() {
    const testing::OpenOutcome opened = testing::OpenProject(window_, Dir());
    ASSERT_TRUE(opened.finished);
    ASSERT_TRUE(opened.ok) << window_->lastError().toStdString();
    ASSERT_TRUE(testing::WaitForRuns(window_));
  }

  // Runs the ticked pipelines now and returns the new records.
  static std::vector<const RunRecord*> RunNow() {
    RunsModel* runs = window_->runsModel();
    const int before = runs->rowCount();
    const auto n = window_->parameterPanel()->selectedPipelines().size();
    window_->rerun(false, /*all=*/true);
    EXPECT_TRUE(testing::WaitUntil(
        [&] { return runs->rowCount() >= before + static_cast<int>(n) && !window_->runManager()->isBusy(); }, 180000));
    std::vector<const RunRecord*> out;
    for (int row = before; row < runs->rowCount(); ++row) out.push_back(runs->runAt(row));
    return out;
  }

  static const RunRecord* Latest(const std::string& pipeline) {
    const RunsModel* runs = window_->runsModel();
    for (int row = runs->rowCount() - 1; row >= 0; --row) {
      if (runs->runAt(row)->pipeline == pipeline) return runs->runAt(row);
    }
    return nullptr;
  }

  // The (window-modal) error boxes an open showed, as a user would: OK.
  static void DismissMessages() {
    for (QWidget* w : QApplication::topLevelWidgets()) {
      if (auto* box = qobject_cast<QMessageBox*>(w); box && box->isVisible()) box->accept();
    }
    QTest::qWait(20);
  }

  static QString RmseCell(int row, int column) {
    const QTableWidgetItem* item = window_->gtPanel()->rmseTable()->item(row, column);
    return item ? item->text() : QString();
  }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
  static double first_amcl_ate_;
};

testing::TempDir* StudioFeaturesTest::tmp_ = nullptr;
StudioWindow* StudioFeaturesTest::window_ = nullptr;
double StudioFeaturesTest::first_amcl_ate_ = 0.0;

TEST_F(StudioFeaturesTest, ThePanelAndTheRunsStartFromTheProjectsPipelineParameters) {
  testing::EventLoopWatch watch;
  watch.Start();
  Open();
  ParameterPanel* params = window_->parameterPanel();
  // project.yaml: emcl2 params {emcl2: {num_particles: 500}}, seed 1.
  EXPECT_EQ(params->value("emcl2", "emcl2.num_particles"), "500");
  EXPECT_EQ(params->currentSetLabel(), "project");
  EXPECT_EQ(params->seed(), 1u);
  const RunRecord* amcl = Latest("amcl");
  ASSERT_NE(amcl, nullptr);
  EXPECT_EQ(amcl->parameter_set, "project");
  EXPECT_EQ(amcl->init, "gt");
  first_amcl_ate_ = amcl->metrics.ate_rmse_m;
  params->setSelectedPipelines({"emcl2"});
  const auto runs = RunNow();
  params->setSelectedPipelines({"amcl", "lidar_odom"});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]->pipeline, "emcl2");
  EXPECT_EQ(runs[0]->assignments, (std::vector<std::string>{"emcl2.num_particles=500"}));
  ASSERT_TRUE(runs[0]->result);
  ASSERT_FALSE(runs[0]->result->snapshots.empty());
  EXPECT_EQ(runs[0]->result->snapshots.back().particles.size(), 500u) << "the run used the project's particle count";
  Record("open + project parameters", watch);
}

TEST_F(StudioFeaturesTest, NamedParameterSetsAreSavedWithTheProjectShownPerRunAndReloaded) {
  ASSERT_TRUE(window_->hasProject());
  testing::EventLoopWatch watch;
  watch.Start();
  ParameterPanel* params = window_->parameterPanel();
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "1500").isEmpty());
  ASSERT_TRUE(params->saveSet("fewer"));
  const std::string file = (fs::path(Dir()) / kParameterSetsFile).string();
  auto saved = ReadParameterSets(file, window_->workspace()->pipelines(), window_->workspace()->session->registry());
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  ASSERT_EQ(saved->size(), 1u);
  EXPECT_EQ((*saved)[0].name, "fewer");
  EXPECT_EQ((*saved)[0].assignments.at("amcl"), (std::vector<std::string>{"amcl.max_particles=1500"}));
  const auto runs = RunNow();
  ASSERT_FALSE(runs.empty());
  RunsModel* model = window_->runsModel();
  const int row = model->rowOfId(runs[0]->id);
  EXPECT_EQ(model->data(model->index(row, RunsModel::kSet), Qt::DisplayRole).toString(), "fewer");
  // Copy batch command: the saved set, on the clipboard.
  const std::string project_file = (fs::path(Dir()) / "project.yaml").string();
  const QString command = window_->copyBatchCommand();
  EXPECT_EQ(command.toStdString(),
            "locstudio-batch report " + project_file + " --param-set fewer --out out/corridor-fewer");
  EXPECT_EQ(QGuiApplication::clipboard()->text(), command);
  // Changed values are no saved set: they are saved under the given name first.
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "1400").isEmpty());
  EXPECT_EQ(window_->copyBatchCommand("fewer still").toStdString(),
            "locstudio-batch report " + project_file + " --param-set 'fewer still' --out out/corridor-fewer_still");
  saved = ReadParameterSets(file, window_->workspace()->pipelines(), window_->workspace()->session->registry());
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  ASSERT_EQ(saved->size(), 2u);
  ASSERT_TRUE(params->loadSet("fewer"));
  Record("saving a parameter set + run", watch);

  Open();  // reopen: the set is back, and compares with the project's
  EXPECT_TRUE(params->setNames().contains("fewer"));
  EXPECT_EQ(params->currentSetLabel(), "project");
  // "fewer" was saved over the project's values: only amcl differs.
  EXPECT_EQ(params->compareSets("project", "fewer").toStdString(), "amcl:\n  amcl.max_particles: 2000 | 1500");
  EXPECT_EQ(params->compareSets("default", "fewer").toStdString(),
            "amcl:\n  amcl.max_particles: 2000 | 1500\nemcl2:\n  emcl2.num_particles: 1000 | 500");
  ASSERT_TRUE(params->loadSet("fewer"));
  EXPECT_EQ(params->value("amcl", "amcl.max_particles"), "1500");

  // A corrupt file: the project still opens, the message names file:line.
  testing::WriteText(file,
                     "schema_version: 1\nsets:\n  - name: bad\n    params:\n      amcl: {amcl.max_particles: -4}\n");
  Open();
  EXPECT_TRUE(window_->lastError().contains(QString::fromStdString(file) + ":5")) << window_->lastError().toStdString();
  EXPECT_FALSE(params->setNames().contains("bad"));
  DismissMessages();
  fs::remove(file);
}

TEST_F(StudioFeaturesTest, RunsUseTheSeedOfThePanelAndTheSameSeedGivesTheSameMetrics) {
  ASSERT_TRUE(window_->hasProject());
  testing::EventLoopWatch watch;
  watch.Start();
  ParameterPanel* params = window_->parameterPanel();
  params->setSelectedPipelines({"amcl"});
  params->seedBox()->setValue(11);
  const auto a = RunNow();
  const auto b = RunNow();
  params->seedBox()->setValue(12);
  const auto c = RunNow();
  params->setSelectedPipelines({"amcl", "lidar_odom"});
  params->seedBox()->setValue(1);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(a[0]->seed, 11u);
  RunsModel* model = window_->runsModel();
  EXPECT_EQ(model->data(model->index(model->rowOfId(a[0]->id), RunsModel::kSeed), Qt::DisplayRole).toString(), "11");
  EXPECT_EQ(a[0]->metrics.ate_rmse_m, b[0]->metrics.ate_rmse_m);
  EXPECT_EQ(a[0]->metrics.ate_max_m, b[0]->metrics.ate_max_m);
  EXPECT_EQ(c[0]->seed, 12u);
  EXPECT_NE(a[0]->metrics.ate_rmse_m, c[0]->metrics.ate_rmse_m) << "another seed, other particles";
  std::printf("ATE seed 11: %.6f, %.6f; seed 12: %.6f m\n", a[0]->metrics.ate_rmse_m, b[0]->metrics.ate_rmse_m,
              c[0]->metrics.ate_rmse_m);
  Record("seeded runs", watch);
}

TEST_F(StudioFeaturesTest, GtPointEditsUndoWithCtrlZAndPointsDragOnTheMap) {
  ASSERT_TRUE(window_->hasProject());
  testing::EventLoopWatch watch;
  watch.Start();
  const Workspace& ws = *window_->workspace();
  MapView* view = window_->mapView();
  GtPointsModel* model = window_->gtModel();
  QUndoStack* stack = window_->document()->undoStack();
  DismissMessages();
  ASSERT_TRUE(testing::WaitUntil([&] { return !window_->runManager()->isBusy(); }, 180000));
  window_->activateWindow();
  view->setFocus();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_)) << "Ctrl+Z needs the window active";
  const int n0 = model->rowCount();
  const int commands0 = stack->count();
  // Place a point on the truth at t = 15 s (between the sampled ones),
  // dragging east for a heading of about 0.
  window_->gtPanel()->placeButton()->click();
  const Timestamp t = ws.StartStamp() + SecondsToStamp(15.0);
  window_->timeline()->setCursor(t);
  const Eigen::Vector2d truth = ws.ground_truth().At(t)->translation().head<2>();
  const QPoint at = view->toWidget(truth).toPoint();
  QTest::mousePress(view, Qt::LeftButton, {}, at);
  QTest::mouseMove(view, at + QPoint(10, 0));
  QTest::mouseRelease(view, Qt::LeftButton, {}, at + QPoint(20, 0));
  window_->gtPanel()->placeButton()->click();  // back to pan
  ASSERT_EQ(model->rowCount(), n0 + 1);
  EXPECT_EQ(stack->count(), commands0 + 1);
  const QString rmse_placed = RmseCell(0, 4);
  const GroundTruthPoint placed = ws.gt_points.back();

  // Drag it 1 m sideways by its marker (pan tool).
  const QPoint from = view->gtPointPixel(n0, false).toPoint();
  const QPoint to = view->toWidget(Eigen::Vector2d(placed.x_m, placed.y_m + 1.0)).toPoint();
  QTest::mousePress(view, Qt::LeftButton, {}, from);
  for (int i = 1; i <= 5; ++i) QTest::mouseMove(view, from + (to - from) * i / 5);
  QTest::mouseRelease(view, Qt::LeftButton, {}, to);
  ASSERT_EQ(model->rowCount(), n0 + 1);
  EXPECT_NEAR(ws.gt_points.back().y_m, placed.y_m + 1.0, 0.1);
  EXPECT_NEAR(ws.gt_points.back().x_m, placed.x_m, 0.1);
  EXPECT_GT(RmseCell(0, 4).toDouble(), rmse_placed.toDouble() + 0.1) << "the RMSE table follows the drag";

  // Turn it by its heading tick to +90 degrees.
  const double yaw0 = ws.gt_points.back().yaw_rad;
  const QPoint tip = view->gtPointPixel(n0, true).toPoint();
  const Eigen::Vector2d c(ws.gt_points.back().x_m, ws.gt_points.back().y_m);
  const QPoint up = view->toWidget(c + 0.8 * Eigen::Vector2d(-std::sin(yaw0), std::cos(yaw0))).toPoint();
  QTest::mousePress(view, Qt::LeftButton, {}, tip);
  QTest::mouseMove(view, (tip + up) / 2);
  QTest::mouseMove(view, up);
  QTest::mouseRelease(view, Qt::LeftButton, {}, up);
  EXPECT_NEAR(std::remainder(ws.gt_points.back().yaw_rad - yaw0, 2 * std::numbers::pi), std::numbers::pi / 2, 0.1);
  EXPECT_EQ(stack->count(), commands0 + 3);

  // Ctrl+Z: the heading, then the position, then the point go back.
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_NEAR(ws.gt_points.back().yaw_rad, yaw0, 1e-9);
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_NEAR(ws.gt_points.back().y_m, placed.y_m, 1e-9);
  EXPECT_EQ(RmseCell(0, 4), rmse_placed);
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(model->rowCount(), n0);
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo
  EXPECT_EQ(model->rowCount(), n0 + 1);
  // Delete and a table edit of the time, both undoable.
  model->removeRows({n0});
  EXPECT_EQ(model->rowCount(), n0);
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(model->rowCount(), n0 + 1);
  ASSERT_TRUE(model->setData(model->index(n0, GtPointsModel::kTime), "16.5", Qt::EditRole));
  EXPECT_EQ(ws.gt_points.back().stamp, ws.StartStamp() + SecondsToStamp(16.5));
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(ws.gt_points.back().stamp, placed.stamp) << "the time of the truth's nearest pass";
  // The click lands on a pixel, not on the truth's exact point: the pass
  // found is within a pixel of where the point is, and near t.
  const double m_per_px = view->scene().view_2d.m_per_px * view->devicePixelRatioF();
  const Eigen::Vector2d at_pass = ws.ground_truth().At(placed.stamp)->translation().head<2>();
  EXPECT_LE((at_pass - Eigen::Vector2d(placed.x_m, placed.y_m)).norm(), 1.5 * m_per_px + 1e-3);
  EXPECT_NEAR(StampToSeconds(placed.stamp - t), 0.0, 0.5);
  EXPECT_FALSE(window_->runManager()->isBusy()) << "GT-point edits re-evaluate, they do not re-run";
  Record("GT point edits, drags and undo", watch);
}

TEST_F(StudioFeaturesTest, TheMaskIsSavedWithTheProjectReloadedAndUsedByTheRuns) {
  ASSERT_TRUE(window_->hasProject());
  testing::EventLoopWatch watch;
  watch.Start();
  MapDocument* doc = window_->document();
  const OccupancyGrid& map = window_->workspace()->map;
  // Mask most of the first corridor (x 5 .. 25 m): the localizer loses those walls.
  doc->paint(MapLayer::kMask, RectCells(map, ClampedCell(map, {5.0, -1.0}), ClampedCell(map, {25.0, 3.5})),
             OccupancyGrid::kOccupied, "mask");
  const OccupancyGrid mask = window_->workspace()->mask;
  ASSERT_TRUE(testing::WaitUntil([&] { return !window_->runManager()->isBusy(); }, 180000));
  ASSERT_TRUE(window_->saveProject({}, StudioWindow::ProjectFileChange::kUpdate).ok())
      << window_->lastError().toStdString();
  EXPECT_TRUE(fs::exists(fs::path(Dir()) / "mask_edited.yaml"));
  EXPECT_TRUE(fs::exists(fs::path(Dir()) / "mask_edited.pgm"));
  Record("mask edit + save", watch);
  Open();
  EXPECT_EQ(window_->workspace()->mask, mask) << "the mask came back";
  EXPECT_FALSE(doc->isModified());
  const RunRecord* amcl = Latest("amcl");
  ASSERT_NE(amcl, nullptr);
  EXPECT_EQ(amcl->parameter_set, "project");
  EXPECT_NE(amcl->metrics.ate_rmse_m, first_amcl_ate_) << "same parameters and seed, masked map";
  std::printf("amcl ATE without the mask %.4f m, with it %.4f m\n", first_amcl_ate_, amcl->metrics.ate_rmse_m);
  // A mask replaced by hand: the saved project names and hashes its mask,
  // so it is a mixed project, refused naming the project file and the mask;
  // the open project stays.
  const std::string project_file = (fs::path(Dir()) / "project.yaml").string();
  const std::string saved = *ReadFileToString(project_file);
  ASSERT_NE(saved.find("mask_sha256:"), std::string::npos) << saved;
  testing::WriteText((fs::path(Dir()) / "mask_edited.yaml").string(), "image: mask_edited.pgm\nresolution: -1\n");
  const testing::OpenOutcome opened = testing::OpenProject(window_, Dir());
  ASSERT_TRUE(opened.finished);
  EXPECT_FALSE(opened.ok);
  EXPECT_TRUE(window_->lastError().contains(QString::fromStdString(project_file + ":")))
      << window_->lastError().toStdString();
  EXPECT_TRUE(window_->lastError().contains("map.mask 'mask_edited.yaml'")) << window_->lastError().toStdString();
  EXPECT_TRUE(window_->hasProject());
  DismissMessages();
  // Without the hash (a project written by hand, or before the hashes) a
  // corrupt mask is a warning: the project opens with an empty mask and a
  // message naming the file.
  std::string unhashed;
  for (std::size_t at = 0, end; at < saved.size(); at = end + 1) {
    end = saved.find('\n', at);
    if (end == std::string::npos) end = saved.size();
    const std::string line = saved.substr(at, end - at);
    if (line.find("mask_sha256:") == std::string::npos) unhashed += line + "\n";
  }
  testing::WriteText(project_file, unhashed);
  Open();
  EXPECT_TRUE(window_->lastError().contains("mask_edited.yaml")) << window_->lastError().toStdString();
  const auto& cells = window_->workspace()->mask.cells();
  EXPECT_TRUE(std::all_of(cells.begin(), cells.end(), [](std::int8_t v) { return v < 50; }));
  DismissMessages();
  fs::remove(fs::path(Dir()) / "mask_edited.yaml");
}

TEST_F(StudioFeaturesTest, CameraKeyframesAreALayerAndClickingOneShowsItsFrame) {
  ASSERT_TRUE(window_->hasProject());
  testing::EventLoopWatch watch;
  watch.Start();
  const Workspace& ws = *window_->workspace();
  ASSERT_TRUE(ws.log->has_camera);
  ASSERT_GE(ws.keyframes.size(), 5u) << "30 s of corridor at 1 frame/s";
  EXPECT_LT(ws.keyframes.size(), static_cast<std::size_t>(ws.log->Count(SensorKind::kRgbd)) + 1);
  MapView* view = window_->mapView();
  EXPECT_EQ(view->scene().keyframes.size(), ws.keyframes.size());
  QCheckBox* layer = nullptr;
  for (QCheckBox* cb : window_->findChildren<QCheckBox*>()) {
    if (cb->text() == "keyframes") layer = cb;
  }
  ASSERT_NE(layer, nullptr);
  layer->setChecked(false);
  EXPECT_TRUE(view->scene().keyframes.empty());
  layer->setChecked(true);
  EXPECT_EQ(view->scene().keyframes.size(), ws.keyframes.size());
  // A keyframe away from every GT point, clicked with the pan tool.
  const KeyframeMarker* pick = nullptr;
  for (const KeyframeMarker& k : ws.keyframes) {
    bool clear = true;
    const QPointF at = view->toWidget(k.T_map_camera.translation());
    for (std::size_t i = 0; i < ws.gt_points.size(); ++i) {
      for (bool tip : {false, true}) {
        const QPointF d = view->gtPointPixel(static_cast<int>(i), tip) - at;
        clear = clear && std::hypot(d.x(), d.y()) > 15.0;
      }
    }
    if (clear && k.stamp > ws.StartStamp() + SecondsToStamp(3.0)) {
      pick = &k;
      break;
    }
  }
  ASSERT_NE(pick, nullptr);
  window_->timeline()->setCursor(ws.StartStamp());
  QTest::mouseClick(view, Qt::LeftButton, {}, view->toWidget(pick->T_map_camera.translation()).toPoint());
  EXPECT_EQ(window_->timeline()->cursor(), pick->stamp);
  EXPECT_EQ(window_->cameraPanel()->shownStamp(), pick->stamp);
  EXPECT_TRUE(window_->cameraPanel()->showsImage());
  Record("keyframes", watch);
}

}  // namespace
}  // namespace locstudio
