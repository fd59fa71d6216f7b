// Comparing runs in the main window, on a copy of the dynamic-corridor
// project shortened to 10 s (under Xvfb): a pinned baseline that every Δ
// and the parameter diff are against, the map edit each run used, runs
// table columns the user resizes with no Δ cut off, later re-runs drawn
// while rows are selected, Compare… with values (not set names) and the
// differing rows marked, and a run over several seeds as one row of
// mean ± std and a band in the error plot. Screenshots of the table and
// the error plot go to $LOCSTUDIO_SCREENSHOT_DIR (default /tmp).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <QAction>
#include <QChartView>
#include <QCheckBox>
#include <QDockWidget>
#include <QHeaderView>
#include <QTabWidget>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>
#include <QXYSeries>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/compare_dialog.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/plots_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/runs_view.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

class StudioCompareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    const fs::path dir = tmp_->path() / "corridor";
    ASSERT_TRUE(testing::CopyCorridorProject(dir, 10));
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
    ASSERT_TRUE(testing::OpenProject(window_, dir.string()).finished);
    ASSERT_TRUE(window_->hasProject()) << window_->lastError().toStdString();
    Idle();
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }

  static void Idle() {
    ASSERT_TRUE(testing::WaitUntil([] { return !window_->runManager()->isBusy(); }, 180000));
  }

  // Waits for `n` more rows and returns the newest.
  static const RunRecord* AwaitRows(int before, int n) {
    RunsModel* runs = window_->runsModel();
    EXPECT_TRUE(
        testing::WaitUntil([&] { return runs->rowCount() >= before + n && !window_->runManager()->isBusy(); }, 180000));
    return runs->runAt(runs->rowCount() - 1);
  }

  static const RunRecord* Latest(const std::string& pipeline) {
    const RunsModel* runs = window_->runsModel();
    for (int row = runs->rowCount() - 1; row >= 0; --row) {
      if (runs->runAt(row)->pipeline == pipeline) return runs->runAt(row);
    }
    return nullptr;
  }

  static const RunRecord* First(const std::string& pipeline) {
    const RunsModel* runs = window_->runsModel();
    for (int row = 0; row < runs->rowCount(); ++row) {
      if (runs->runAt(row)->pipeline == pipeline) return runs->runAt(row);
    }
    return nullptr;
  }

  static QString Cell(const RunRecord* r, int column, int role = Qt::DisplayRole) {
    RunsModel* runs = window_->runsModel();
    return runs->data(runs->index(runs->rowOfId(r->id), column), role).toString();
  }

  static std::vector<std::string> MapTrajectories() {
    std::vector<std::string> out;
    for (const auto& t : window_->mapView()->scene().trajectories) out.push_back(t.name);
    return out;
  }

  static std::vector<std::string> ErrorPlotSeries() {
    auto* view = qobject_cast<QChartView*>(window_->plots()->tabs()->widget(0));
    std::vector<std::string> out;
    for (QAbstractSeries* s : view->chart()->series()) out.push_back(s->name().toStdString());
    return out;
  }

  static void Shot(QWidget* w, const char* name) {
    QTest::qWait(150);
    const QString dir = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR", "/tmp");
    const QString path = dir + "/" + name;
    EXPECT_TRUE(w->grab().save(path)) << path.toStdString();
    std::printf("screenshot %s\n", qPrintable(path));
  }

  static bool Contains(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
};

testing::TempDir* StudioCompareTest::tmp_ = nullptr;
StudioWindow* StudioCompareTest::window_ = nullptr;

TEST_F(StudioCompareTest, DeltasAndTheParameterDiffAreAgainstThePinnedBaselineAndNameTheMapEdit) {
  RunsModel* runs = window_->runsModel();
  RunsView* view = window_->runsView();
  ParameterPanel* params = window_->parameterPanel();
  const RunRecord* base = Latest("amcl");
  ASSERT_NE(base, nullptr);
  EXPECT_EQ(Cell(base, RunsModel::kMap), "original");
  // Pinned from the runs table (the context menu's action on the current row).
  view->setCurrentIndex(runs->index(runs->rowOfId(base->id), RunsModel::kAte));
  ASSERT_TRUE(view->actions().contains(view->pinAction()));
  view->pinAction()->trigger();
  ASSERT_EQ(runs->baselineId(), base->id);
  EXPECT_EQ(Cell(base, RunsModel::kDiff), "baseline");
  EXPECT_EQ(runs->headerData(RunsModel::kAteDelta, Qt::Horizontal, Qt::DisplayRole).toString(),
            QString("Δ ATE vs #%1").arg(base->id));

  // A wall painted on the map: every ticked pipeline re-runs on "edit 1".
  MapDocument* doc = window_->document();
  const OccupancyGrid& map = window_->workspace()->map;
  doc->paint(MapLayer::kMap, RectCells(map, ClampedCell(map, {3.0, 0.5}), ClampedCell(map, {3.3, 0.8})),
             OccupancyGrid::kOccupied, "paint wall");
  int before = runs->rowCount();
  AwaitRows(before, 4);
  const RunRecord* mcl = Latest("mcl");
  ASSERT_GT(mcl->id, base->id);
  EXPECT_EQ(Cell(mcl, RunsModel::kMap), "edit 1");
  // The Δ of another pipeline's run is against the baseline, not its own previous run.
  const double d = std::round((mcl->metrics.ate_rmse_m - base->metrics.ate_rmse_m) * 1000) / 1000;
  EXPECT_EQ(Cell(mcl, RunsModel::kAteDelta), (d > 0 ? "+" : "") + QString::number(d == 0 ? 0.0 : d, 'f', 3));
  EXPECT_NE(Cell(mcl, RunsModel::kAteDelta), "-0.000") << "a change that rounds to nothing has no sign";
  EXPECT_TRUE(Cell(mcl, RunsModel::kDiff).startsWith("pipeline amcl→mcl")) << Cell(mcl, RunsModel::kDiff).toStdString();
  EXPECT_TRUE(Cell(mcl, RunsModel::kAteDelta, Qt::ToolTipRole).contains(QString("baseline #%1").arg(base->id)));

  // A mask too, then fewer particles for amcl: the diff names the value
  // before and after, the map column both edits.
  doc->paint(MapLayer::kMask, RectCells(map, ClampedCell(map, {6.0, 0.0}), ClampedCell(map, {7.0, 1.0})),
             OccupancyGrid::kOccupied, "mask");
  AwaitRows(runs->rowCount(), 4);
  params->setSelectedPipelines({"amcl"});
  before = runs->rowCount();
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "1000").isEmpty());
  const RunRecord* fewer = AwaitRows(before, 1);
  ASSERT_EQ(fewer->pipeline, "amcl");
  EXPECT_EQ(Cell(fewer, RunsModel::kMap), "edit 2 + mask");
  EXPECT_EQ(Cell(fewer, RunsModel::kDiff), "amcl.max_particles 2000→1000");
  EXPECT_NE(Cell(fewer, RunsModel::kAteDelta), "");
  // Undo the mask: back to the map of edit 1; a new edit is never a number shown before.
  QUndoStack* stack = doc->undoStack();
  stack->undo();
  EXPECT_EQ(doc->revisionLabel(), "edit 1");
  doc->paint(MapLayer::kMap, RectCells(map, ClampedCell(map, {4.0, 0.5}), ClampedCell(map, {4.3, 0.8})),
             OccupancyGrid::kOccupied, "paint wall");
  EXPECT_EQ(doc->revisionLabel(), "edit 3");
  Idle();

  // Columns the user resizes, each Δ and its header readable in full.
  QHeaderView* header = view->horizontalHeader();
  for (int c = 0; c < RunsModel::kDiff; ++c) {
    EXPECT_EQ(header->sectionResizeMode(c), QHeaderView::Interactive) << c;
  }
  const QFontMetrics fm(view->font());
  for (int c :
       {int(RunsModel::kAteDelta), int(RunsModel::kGtDelta), int(RunsModel::kLostDelta), int(RunsModel::kAte)}) {
    const QString title = runs->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString();
    EXPECT_LE(QFontMetrics(header->font()).horizontalAdvance(title) + 12, view->columnWidth(c)) << title.toStdString();
    for (int row = 0; row < runs->rowCount(); ++row) {
      const QString text = runs->data(runs->index(row, c), Qt::DisplayRole).toString();
      EXPECT_LE(fm.horizontalAdvance(text) + 8, view->columnWidth(c)) << text.toStdString() << " cut off";
    }
  }
  window_->dock("Runs")->raise();
  Shot(window_->dock("Runs"), "locstudio_runs_baseline.png");
  // The whole table, every column in view (the same widget, wider).
  RunsView wide(runs);
  wide.resize(1500, 24 * (runs->rowCount() + 1) + 8);
  wide.show();
  Shot(&wide, "locstudio_runs_baseline_wide.png");
  params->setSelectedPipelines({"mcl", "amcl", "emcl2", "lidar_odom"});
}

TEST_F(StudioCompareTest, SelectingRunsToCompareDoesNotHideALaterReRun) {
  RunsModel* runs = window_->runsModel();
  RunsView* view = window_->runsView();
  ParameterPanel* params = window_->parameterPanel();
  runs->setBaseline(0);
  const RunRecord* old_mcl = First("mcl");
  ASSERT_NE(old_mcl, nullptr);
  view->selectRow(runs->rowOfId(old_mcl->id));
  QTest::qWait(20);
  const std::string old_name = "mcl #" + std::to_string(old_mcl->id);
  EXPECT_TRUE(Contains(MapTrajectories(), old_name));
  EXPECT_EQ(window_->displayedRuns().size(), 1u);
  // Re-run amcl while the old mcl run is selected: the new run is drawn beside it.
  params->setSelectedPipelines({"amcl"});
  const int before = runs->rowCount();
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "1500").isEmpty());
  const RunRecord* fresh = AwaitRows(before, 1);
  ASSERT_EQ(fresh->pipeline, "amcl");
  QTest::qWait(20);
  const std::string fresh_name = "amcl #" + std::to_string(fresh->id);
  EXPECT_TRUE(Contains(MapTrajectories(), fresh_name)) << "the re-run is hidden from the map";
  EXPECT_TRUE(Contains(ErrorPlotSeries(), fresh_name)) << "the re-run is hidden from the error plot";
  EXPECT_TRUE(Contains(MapTrajectories(), old_name)) << "the selected run is still drawn";
  EXPECT_FALSE(runs->data(runs->index(runs->rowOfId(fresh->id), RunsModel::kPipeline), Qt::DecorationRole).isNull())
      << "its row has the swatch of a drawn run";
  // The pinned baseline is drawn too, beside the latest runs.
  view->clearSelection();
  const RunRecord* first_amcl = First("amcl");
  ASSERT_NE(first_amcl, fresh);
  view->setCurrentIndex(runs->index(runs->rowOfId(first_amcl->id), RunsModel::kId));
  view->clearSelection();
  view->pinAction()->trigger();
  QTest::qWait(20);
  EXPECT_TRUE(Contains(MapTrajectories(), "amcl #" + std::to_string(first_amcl->id)));
  EXPECT_TRUE(Contains(MapTrajectories(), fresh_name));
  view->unpinAction()->trigger();
  QTest::qWait(20);
  EXPECT_FALSE(Contains(MapTrajectories(), "amcl #" + std::to_string(first_amcl->id)));
  params->setSelectedPipelines({"mcl", "amcl", "emcl2", "lidar_odom"});
}

TEST_F(StudioCompareTest, CompareShowsEachSetsValuesAndMarksTheRowsThatDiffer) {
  ParameterPanel* params = window_->parameterPanel();
  ASSERT_TRUE(params->loadSet("project"));
  ASSERT_TRUE(params->setValue("amcl", "amcl.max_particles", "1000").isEmpty());
  ASSERT_TRUE(params->saveSet("fewer"));
  // The values, not "default"; the section once, not the pipeline's name before it.
  EXPECT_EQ(params->compareSets("project", "fewer").toStdString(), "amcl:\n  amcl.max_particles: 2000 | 1000");
  EXPECT_EQ(params->compareSets("default", "fewer").toStdString(),
            "amcl:\n  amcl.max_particles: 2000 | 1000\nemcl2:\n  emcl2.num_particles: 1000 | 500");
  CompareDialog dialog(params->compareTable({"project", "fewer"}), "project vs fewer");
  QTableWidget* table = dialog.table();
  ASSERT_EQ(table->rowCount(), 1) << "only the differing rows";
  EXPECT_EQ(table->item(0, 0)->text(), "≠");
  EXPECT_EQ(table->item(0, 1)->text(), "amcl");
  EXPECT_EQ(table->item(0, 2)->text(), "amcl.max_particles");
  EXPECT_EQ(table->item(0, 3)->text(), "2000");
  EXPECT_EQ(table->item(0, 4)->text(), "1000");
  EXPECT_EQ(table->horizontalHeaderItem(3)->text(), "project");
  dialog.showAll()->setChecked(true);
  EXPECT_GT(table->rowCount(), 20) << "every parameter of every pipeline";
  int marked = 0;
  for (int r = 0; r < table->rowCount(); ++r) marked += table->item(r, 0)->text() == "≠" ? 1 : 0;
  EXPECT_EQ(marked, 1);

  // Runs compared: the selected runs' values side by side.
  RunsModel* runs = window_->runsModel();
  RunsView* view = window_->runsView();
  const RunRecord* a = First("amcl");   // as opened
  const RunRecord* b = Latest("amcl");  // max_particles 1500
  ASSERT_NE(a, b);
  view->clearSelection();
  view->selectionModel()->select(runs->index(runs->rowOfId(a->id), 0),
                                 QItemSelectionModel::Select | QItemSelectionModel::Rows);
  view->selectionModel()->select(runs->index(runs->rowOfId(b->id), 0),
                                 QItemSelectionModel::Select | QItemSelectionModel::Rows);
  auto* runs_dialog = qobject_cast<CompareDialog*>(view->compareSelected());
  ASSERT_NE(runs_dialog, nullptr);
  bool found = false;
  QTableWidget* rt = runs_dialog->table();
  for (int r = 0; r < rt->rowCount(); ++r) {
    if (rt->item(r, 2)->text() != "amcl.max_particles") continue;
    found = true;
    EXPECT_EQ(rt->item(r, 0)->text(), "≠");
    EXPECT_EQ(rt->item(r, 3)->text(), "2000");
    EXPECT_EQ(rt->item(r, 4)->text(), "1500");
  }
  EXPECT_TRUE(found);
  Shot(runs_dialog, "locstudio_compare_runs.png");
  runs_dialog->close();
  view->clearSelection();
}

TEST_F(StudioCompareTest, ARunOverSeedsIsOneRowOfMeanAndStdAndABandInTheErrorPlot) {
  RunsModel* runs = window_->runsModel();
  ParameterPanel* params = window_->parameterPanel();
  ASSERT_TRUE(params->loadSet("project"));
  params->setSelectedPipelines({"amcl"});
  Idle();
  // One seed on the map as it is now, for the group's seed 1 to be held against.
  const int before_single = runs->rowCount();
  window_->rerun(false, true);
  const RunRecord* single = AwaitRows(before_single, 1);
  ASSERT_EQ(single->seed, 1u);
  const int before = runs->rowCount();
  params->setSelectedPipelines({"amcl", "emcl2"});
  window_->runOverSeeds(3);
  AwaitRows(before, 2);
  ASSERT_EQ(runs->rowCount(), before + 2) << "one row for each pipeline's three seeds";
  const RunRecord* group = Latest("amcl");
  ASSERT_TRUE(group->isSeedGroup());
  ASSERT_EQ(group->seed_runs.size(), 3u);
  EXPECT_EQ(group->seed_runs[0]->seed, 1u);
  EXPECT_EQ(group->seed_runs[2]->seed, 3u);
  // Each seed went the one run path: seed 1 is the single run of seed 1, bit for bit.
  EXPECT_EQ(group->seed_runs[0]->metrics.ate_rmse_m, single->metrics.ate_rmse_m);
  double sum = 0, sq = 0;
  for (const auto& s : group->seed_runs) sum += s->metrics.ate_rmse_m;
  const double mean = sum / 3;
  for (const auto& s : group->seed_runs) sq += (s->metrics.ate_rmse_m - mean) * (s->metrics.ate_rmse_m - mean);
  EXPECT_NEAR(group->metrics.ate_rmse_m, mean, 1e-12);
  EXPECT_NEAR(group->metrics_std.ate_rmse_m, std::sqrt(sq / 2), 1e-12);
  EXPECT_EQ(Cell(group, RunsModel::kAte),
            QString::number(mean, 'f', 3) + " ± " + QString::number(std::sqrt(sq / 2), 'f', 3));
  EXPECT_EQ(Cell(group, RunsModel::kSeed), "1–3");
  const QString tip = Cell(group, RunsModel::kAte, Qt::ToolTipRole);
  for (const auto& s : group->seed_runs) {
    EXPECT_TRUE(tip.contains(
        QString("seed %1 (#%2): ATE [m] %3").arg(s->seed).arg(s->id).arg(s->metrics.ate_rmse_m, 0, 'f', 3)))
        << tip.toStdString();
  }
  // A GT point moved 1 m: every seed is re-evaluated, and the row's mean with them.
  const GroundTruthPoint p0 = window_->workspace()->gt_points.at(0);
  const double gt_before = group->metrics.gt_rmse_xy_m;
  window_->gtModel()->movePoint(0, p0.x_m, p0.y_m + 1.0);
  double gt_sum = 0;
  for (const auto& s : group->seed_runs) gt_sum += s->metrics.gt_rmse_xy_m;
  EXPECT_GT(group->metrics.gt_rmse_xy_m, gt_before + 0.1);
  EXPECT_NEAR(group->metrics.gt_rmse_xy_m, gt_sum / 3, 1e-12);
  window_->document()->undoStack()->undo();
  EXPECT_NEAR(group->metrics.gt_rmse_xy_m, gt_before, 1e-12);
  // Drawn as the latest amcl run: its mean line and the band of ± std.
  QTest::qWait(20);
  EXPECT_EQ(window_->plots()->bandCount(), 2) << "amcl's and emcl2's";
  EXPECT_TRUE(Contains(ErrorPlotSeries(), "amcl #" + std::to_string(group->id) + " mean ± sd"));
  window_->dock("Plots")->raise();
  window_->plots()->tabs()->setCurrentIndex(0);
  Shot(window_->dock("Plots"), "locstudio_error_band.png");
  window_->dock("Runs")->raise();
  Shot(window_->dock("Runs"), "locstudio_runs_seeds.png");
  Shot(window_, "locstudio_compare_window.png");
  params->setSelectedPipelines({"mcl", "amcl", "emcl2", "lidar_odom"});
}

}  // namespace
}  // namespace locstudio
