// GT points timed from the ground truth's nearest pass, not the timeline
// cursor (under Xvfb, the main window on a copy of dynamic-corridor cut to
// 30 s): a point placed with the cursor at the log start keeps the runs'
// RMSE at GT points sub-metre; a point far from every pass is flagged; the
// runs whose point figures an edit changed are marked in the runs table and
// named in the log; headings are dragged on the map and set from the panel.
// Then the panel alone, on runs without ground truth: the reference combo's
// default (baseline, else the latest run) and re-timing on a move.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableView>
#include <QTest>
#include <QUndoStack>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/gt_points_panel.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/runs_view.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

class StudioGtPointsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    const fs::path dir = tmp_->path() / "corridor";
    ASSERT_TRUE(testing::CopyCorridorProject(dir, 30));
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
    const testing::OpenOutcome opened = testing::OpenProject(window_, dir.string());
    ASSERT_TRUE(opened.finished);
    ASSERT_TRUE(opened.ok) << window_->lastError().toStdString();
    ASSERT_TRUE(testing::WaitForRuns(window_));
    ASSERT_GT(window_->runsModel()->rowCount(), 0);
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }

  void SetUp() override {
    ASSERT_TRUE(window_->hasProject());
    stack0_ = window_->document()->undoStack()->index();
    window_->timeline()->setCursor(window_->workspace()->StartStamp());  // the cursor at 0.000
  }
  // Each test leaves the points as the project has them.
  void TearDown() override {
    QUndoStack* stack = window_->document()->undoStack();
    while (stack->index() > stack0_) stack->undo();
    if (window_->mapView()->tool() != MapView::Tool::kPan) window_->gtPanel()->placeButton()->click();
  }

  static const Workspace& Ws() { return *window_->workspace(); }
  static GtPointsModel* Model() { return window_->gtModel(); }
  static MapView* View() { return window_->mapView(); }
  static Eigen::Vector2d TruthAt(double seconds) {
    return Ws().ground_truth().At(Ws().StartStamp() + SecondsToStamp(seconds))->translation().head<2>();
  }
  static double TruthYawAt(double seconds) {
    return Ws().ground_truth().At(Ws().StartStamp() + SecondsToStamp(seconds))->ToPose2().yaw();
  }
  // Places a point with the place tool: a click, or a press dragged by `drag` px (a heading).
  static void Place(const Eigen::Vector2d& p_map, QPoint drag = {}) {
    if (View()->tool() != MapView::Tool::kPlaceGtPoint) window_->gtPanel()->placeButton()->click();
    const QPoint at = View()->toWidget(p_map).toPoint();
    QTest::mousePress(View(), Qt::LeftButton, {}, at);
    if (!drag.isNull()) QTest::mouseMove(View(), at + drag / 2);
    QTest::mouseRelease(View(), Qt::LeftButton, {}, at + drag);
    window_->gtPanel()->placeButton()->click();  // back to pan
  }
  static void Drag(QPoint from, QPoint to, Qt::KeyboardModifiers modifiers = {}) {
    QTest::mousePress(View(), Qt::LeftButton, modifiers, from);
    for (int i = 1; i <= 5; ++i) QTest::mouseMove(View(), from + (to - from) * i / 5);
    QTest::mouseRelease(View(), Qt::LeftButton, modifiers, to);
  }
  static QString LogText() {
    auto* log = qobject_cast<QPlainTextEdit*>(window_->dock("Log")->widget());
    return log ? log->toPlainText() : QString();
  }
  static std::vector<double> GtRmse() {
    std::vector<double> out;
    for (const auto& r : window_->runsModel()->runs()) out.push_back(r->metrics.gt_rmse_xy_m);
    return out;
  }
  static QString RunsCell(int row, int column, int role = Qt::DisplayRole) {
    const RunsModel* m = window_->runsModel();
    return m->data(m->index(row, column), role).toString();
  }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
  int stack0_ = 0;
};

testing::TempDir* StudioGtPointsTest::tmp_ = nullptr;
StudioWindow* StudioGtPointsTest::window_ = nullptr;

TEST_F(StudioGtPointsTest, APointPlacedWithTheCursorAtTheStartTakesTheTruthsNearestPassTime) {
  EXPECT_EQ(window_->gtPanel()->referenceCombo()->currentText(), "ground truth");
  const std::vector<double> before = GtRmse();
  const int n0 = Model()->rowCount();
  // On the truth at 15 s, between the project's points (every 10 s); the cursor is at 0.
  Place(TruthAt(15.0));
  ASSERT_EQ(Model()->rowCount(), n0 + 1);
  const GroundTruthPoint& p = Ws().gt_points.back();
  EXPECT_NEAR(StampToSeconds(p.stamp - Ws().StartStamp()), 15.0, 0.1) << "the nearest pass, not the cursor's 0.000";
  EXPECT_FALSE(p.has_yaw) << "a click gives no heading: a GT point's heading is what the user measured";
  EXPECT_EQ(Model()->timeSource(n0), GtPointTime::kPass);
  EXPECT_FALSE(Model()->isFar(n0));
  EXPECT_TRUE(LogText().contains("from the nearest pass of ground truth")) << LogText().toStdString();
  // Every finished run's RMSE at GT points stays at the scale of the other points.
  const std::vector<double> after = GtRmse();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    std::printf("run %zu: RMSE at GT points %.3f -> %.3f m\n", i, before[i], after[i]);
    if (!std::isfinite(before[i])) continue;
    EXPECT_LT(after[i], std::max(1.0, 1.5 * before[i])) << "run row " << i;
    EXPECT_LT(std::abs(after[i] - before[i]), 0.25) << "run row " << i;
  }
  // Moved 1 m along the way it drives: re-timed from the new nearest pass.
  const double yaw = TruthYawAt(15.0);
  const Eigen::Vector2d ahead = TruthAt(15.0) + 1.0 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  const Timestamp placed = p.stamp;
  Drag(View()->gtPointPixel(n0, false).toPoint(), View()->toWidget(ahead).toPoint());
  EXPECT_GT(Ws().gt_points.back().stamp, placed) << "further along the path, later";
  EXPECT_TRUE(LogText().contains("re-timed")) << LogText().toStdString();
  // Typed in the table, the time is the user's: a move keeps it.
  ASSERT_TRUE(
      window_->gtPanel()->table()->model()->setData(Model()->index(n0, GtPointsModel::kTime), "14.000", Qt::EditRole));
  EXPECT_EQ(Model()->timeSource(n0), GtPointTime::kGiven);
  Drag(View()->gtPointPixel(n0, false).toPoint(), View()->toWidget(TruthAt(17.0)).toPoint());
  EXPECT_EQ(Ws().gt_points.back().stamp, Ws().StartStamp() + SecondsToStamp(14.0));
}

TEST_F(StudioGtPointsTest, APointFarFromEveryPassIsFlaggedWithItsDistanceAndLogged) {
  const int n0 = Model()->rowCount();
  const double yaw = TruthYawAt(12.0);
  const Eigen::Vector2d left(-std::sin(yaw), std::cos(yaw));
  Place(TruthAt(12.0));
  Place(TruthAt(12.0) + 3.0 * left);
  ASSERT_EQ(Model()->rowCount(), n0 + 2);
  const int near = n0, far = n0 + 1;
  const double d = Model()->passDistance(far);
  EXPECT_GT(d, 2.5);
  EXPECT_LT(d, 3.1);
  const QModelIndex name = Model()->index(far, GtPointsModel::kName);
  EXPECT_FALSE(Model()->data(name, Qt::DecorationRole).isNull()) << "a warning icon";
  EXPECT_TRUE(Model()->data(name, Qt::BackgroundRole).isValid()) << "a warning colour";
  const QString tip = Model()->data(name, Qt::ToolTipRole).toString();
  EXPECT_TRUE(tip.contains(QString::number(d, 'f', 2) + " m from the nearest pass of ground truth"))
      << tip.toStdString();
  EXPECT_TRUE(LogText().contains(QString("is %1 m from every pass of ground truth").arg(d, 0, 'f', 2)))
      << LogText().toStdString();
  const QModelIndex near_name = Model()->index(near, GtPointsModel::kName);
  EXPECT_TRUE(Model()->data(near_name, Qt::DecorationRole).isNull()) << "on the path: no flag";
  EXPECT_FALSE(Model()->data(near_name, Qt::BackgroundRole).isValid());
  // The threshold is the panel's: beyond 5 m, the point is near enough.
  QDoubleSpinBox* threshold = window_->gtPanel()->farThresholdBox();
  threshold->setValue(5.0);
  EXPECT_TRUE(Model()->data(name, Qt::DecorationRole).isNull());
  threshold->setValue(GtPointsModel::kDefaultFarThresholdM);
  EXPECT_FALSE(Model()->data(name, Qt::DecorationRole).isNull());
}

TEST_F(StudioGtPointsTest, FinishedRunsShowTheirRecomputedPointFiguresUntilAcknowledged) {
  RunsModel* runs = window_->runsModel();
  const int rows = runs->rowCount();
  std::vector<QString> figures;
  for (int row = 0; row < rows; ++row) {
    EXPECT_FALSE(RunsCell(row, RunsModel::kGt).contains(QStringLiteral("↻")));
    figures.push_back(RunsCell(row, RunsModel::kGt));
  }
  // The project's point at 10 s dragged 1 m sideways on the map.
  const GroundTruthPoint p1 = Ws().gt_points.at(1);
  const QPoint from = View()->gtPointPixel(1, false).toPoint();
  Drag(from, View()->toWidget(Eigen::Vector2d(p1.x_m, p1.y_m + 1.0)).toPoint());
  ASSERT_NE(Ws().gt_points.at(1).y_m, p1.y_m);
  QStringList ids;
  for (int row = 0; row < rows; ++row) {
    const QString cell = RunsCell(row, RunsModel::kGt);
    EXPECT_TRUE(cell.endsWith(QStringLiteral(" ↻"))) << cell.toStdString();
    EXPECT_NE(cell, figures[static_cast<std::size_t>(row)] + QStringLiteral(" ↻")) << "the new figure";
    const QString tip = RunsCell(row, RunsModel::kGt, Qt::ToolTipRole);
    EXPECT_TRUE(tip.contains("recomputed after a GT point edit at ")) << tip.toStdString();
    EXPECT_TRUE(tip.contains("was " + figures[static_cast<std::size_t>(row)] + " m")) << tip.toStdString();
    ids << QString("#%1").arg(runs->runAt(row)->id);
  }
  EXPECT_TRUE(LogText().contains("GT points changed: recomputed point metrics of runs " + ids.join(", ")))
      << LogText().toStdString();
  // A click on the first run's cell acknowledges it; the others stay marked.
  window_->dock("Runs")->raise();
  RunsView* view = window_->runsView();
  const QModelIndex cell = runs->index(0, RunsModel::kGt);
  view->scrollTo(cell);
  QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, view->visualRect(cell).center());
  EXPECT_FALSE(RunsCell(0, RunsModel::kGt).contains(QStringLiteral("↻")));
  ASSERT_GT(rows, 1);
  EXPECT_TRUE(RunsCell(1, RunsModel::kGt).contains(QStringLiteral("↻")));
  // Undone: the others are back at the figures they finished with, unmarked;
  // the acknowledged one changed again, so it is marked again.
  window_->document()->undoStack()->undo();
  EXPECT_EQ(RunsCell(0, RunsModel::kGt), figures[0] + QStringLiteral(" ↻"));
  for (int row = 1; row < rows; ++row) EXPECT_EQ(RunsCell(row, RunsModel::kGt), figures[static_cast<std::size_t>(row)]);
  runs->acknowledgeGtRecompute(0);
  EXPECT_EQ(RunsCell(0, RunsModel::kGt), figures[0]);
}

TEST_F(StudioGtPointsTest, AHeadingIsDraggedOnTheMapAndTakenFromThePassInThePanel) {
  const int n0 = Model()->rowCount();
  Place(TruthAt(15.0));
  ASSERT_EQ(Model()->rowCount(), n0 + 1);
  ASSERT_FALSE(Ws().gt_points.back().has_yaw);
  // No heading tick to grab: Shift drags the heading from the marker, here to north (+90 deg).
  const Eigen::Vector2d c(Ws().gt_points.back().x_m, Ws().gt_points.back().y_m);
  const Timestamp stamp = Ws().gt_points.back().stamp;
  Drag(View()->gtPointPixel(n0, false).toPoint(), View()->toWidget(c + Eigen::Vector2d(0, 0.8)).toPoint(),
       Qt::ShiftModifier);
  ASSERT_TRUE(Ws().gt_points.back().has_yaw);
  EXPECT_NEAR(Ws().gt_points.back().yaw_rad, kPi / 2, 0.1);
  EXPECT_NEAR(Ws().gt_points.back().x_m, c.x(), 1e-9) << "turned, not moved";
  EXPECT_EQ(Ws().gt_points.back().stamp, stamp);
  // Now by its tick's tip, to west.
  Drag(View()->gtPointPixel(n0, true).toPoint(), View()->toWidget(c + Eigen::Vector2d(-0.8, 0)).toPoint());
  EXPECT_NEAR(std::abs(Ws().gt_points.back().yaw_rad), kPi, 0.1);
  // The panel: the pass heading for the selected point, then a heading typed in its table.
  GtPointsPanel* panel = window_->gtPanel();
  panel->table()->selectRow(n0);
  panel->passHeadingButton()->click();
  EXPECT_NEAR(AngleDiff(Ws().gt_points.back().yaw_rad, TruthYawAt(15.0)), 0.0, 0.05);
  ASSERT_TRUE(panel->table()->model()->setData(Model()->index(n0, GtPointsModel::kYaw), "45", Qt::EditRole));
  EXPECT_NEAR(Ws().gt_points.back().yaw_rad, kPi / 4, 1e-9);
  EXPECT_EQ(Model()->data(Model()->index(n0, GtPointsModel::kYaw), Qt::DisplayRole).toString(), "45.0");
}

// ---- The panel alone: a log without ground truth, runs as the reference.

std::shared_ptr<RunRecord> FakeRun(int id, const std::string& pipeline, double y_m) {
  // Along x at 1 m/s from 0 to 10 s, at height y.
  auto result = std::make_shared<RunResult>();
  for (int t = 0; t <= 10; ++t) result->trajectory.Add(SecondsToStamp(t), Pose2(t, y_m, 0.0));
  auto r = std::make_shared<RunRecord>();
  r->id = id;
  r->pipeline = pipeline;
  r->result = result;
  return r;
}

TEST(GtPointsPanelReference, WithoutGroundTruthTheBaselineElseTheLatestRunTimesNewPoints) {
  std::vector<GroundTruthPoint> points;
  GtPointsModel model;
  model.reset(&points, 0);
  RunsModel runs;
  GtPointsPanel panel(&model);
  panel.setGroundTruth(nullptr);
  panel.setRunsModel(&runs);
  QStringList log;
  QObject::connect(&panel, &GtPointsPanel::message, [&](const QString& m) { log << m; });
  QComboBox* combo = panel.referenceCombo();
  // No reference at all: the cursor time, and the log says so.
  EXPECT_EQ(combo->currentText(), "none: the cursor time");
  model.placePoint(3.0, 0.0, 0.0, false, SecondsToStamp(7.0));
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].stamp, SecondsToStamp(7.0));
  EXPECT_EQ(model.timeSource(0), GtPointTime::kCursor);
  ASSERT_FALSE(log.isEmpty());
  EXPECT_TRUE(log.last().contains("no reference trajectory")) << log.last().toStdString();

  runs.addRun(FakeRun(1, "amcl", 0.0));
  runs.addRun(FakeRun(2, "mcl", 1.0));
  EXPECT_EQ(combo->count(), 2) << "no ground truth entry";
  EXPECT_EQ(combo->currentText(), "mcl #2") << "the latest run";
  ASSERT_TRUE(runs.setBaseline(1));
  EXPECT_EQ(combo->currentText(), "amcl #1") << "the pinned baseline";
  // Timed from amcl #1's nearest pass: x 4.5 is passed at 4.5 s.
  model.placePoint(4.5, 0.2, 0.0, false, SecondsToStamp(9.0));
  EXPECT_EQ(points[1].stamp, SecondsToStamp(4.5));
  EXPECT_TRUE(log.last().contains("from the nearest pass of amcl #1")) << log.last().toStdString();
  // The cursor-timed point, moved, is timed from the pass now that there is one.
  model.movePoint(0, 2.0, 0.0);
  EXPECT_EQ(points[0].stamp, SecondsToStamp(2.0));
  EXPECT_EQ(model.timeSource(0), GtPointTime::kPass);
  // Picked by the user, mcl #2 stays the reference when another run arrives.
  combo->setCurrentIndex(combo->findText("mcl #2"));
  runs.addRun(FakeRun(3, "emcl2", 5.0));
  EXPECT_EQ(combo->currentText(), "mcl #2");
  model.movePoint(1, 6.0, 1.5);
  EXPECT_EQ(points[1].stamp, SecondsToStamp(6.0));
  EXPECT_NEAR(model.passDistance(1), 0.5, 1e-12) << "from mcl #2 at y = 1";
  // 2.5 m from every pass of mcl #2: flagged.
  model.movePoint(1, 6.0, 3.5);
  EXPECT_TRUE(model.isFar(1));
  EXPECT_TRUE(log.last().contains("is 2.50 m from every pass of mcl #2")) << log.last().toStdString();
  // A new project: the pick is forgotten, back to the default (the latest run).
  runs.clear();
  runs.addRun(FakeRun(4, "amcl", 0.0));
  panel.setGroundTruth(nullptr);
  EXPECT_EQ(combo->currentText(), "amcl #4");
}

}  // namespace
}  // namespace locstudio
