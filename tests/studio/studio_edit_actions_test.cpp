// The main window's file and edit actions on a copy of the dynamic-corridor
// project shortened to 10 s (under Xvfb): Save is disabled until a project
// is open, Ctrl+Y redoes as well as Ctrl+Shift+Z, an edit and its undo
// leave nothing to save (no "unsaved edits" question), each run keeps one
// colour (never the ground truth's) in the map view, the plots and the
// runs table, and the real executable reports a project it cannot open on
// stderr as well.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <QAction>
#include <QChartView>
#include <QColor>
#include <QTabWidget>
#include <QTableView>
#include <QXYSeries>
#include <QApplication>
#include <QMessageBox>
#include <QProcess>
#include <QProcessEnvironment>
#include <QPushButton>
#include <QTest>
#include <QTimer>
#include <QUndoStack>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/plots_panel.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/runs_view.h"
#include "engine/plot/palette.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

class StudioEditActionsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    const fs::path dir = tmp_->path() / "corridor";
    ASSERT_TRUE(testing::CopyCorridorProject(dir, 10));
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }

  static bool Open() { return testing::OpenProject(window_, tmp_->File("corridor")) && testing::WaitForRuns(window_); }

  static GroundTruthPoint SomePoint() {
    GroundTruthPoint p;
    p.stamp = window_->workspace()->StartStamp();
    p.x_m = 1.0;
    p.y_m = 1.0;
    return p;
  }

  // Reopens the project; true when the "unsaved edits" question came up
  // (answered Discard, as a user would to go on).
  static bool ReopenAsksAboutUnsavedEdits() {
    bool asked = false;
    QTimer::singleShot(300, [&] {
      for (QWidget* w : QApplication::topLevelWidgets()) {
        auto* box = qobject_cast<QMessageBox*>(w);
        if (box == nullptr || !box->isVisible() || box->button(QMessageBox::Discard) == nullptr) continue;
        asked = true;
        box->button(QMessageBox::Discard)->click();
      }
    });
    EXPECT_TRUE(Open());
    return asked;
  }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
};

testing::TempDir* StudioEditActionsTest::tmp_ = nullptr;
StudioWindow* StudioEditActionsTest::window_ = nullptr;

TEST_F(StudioEditActionsTest, SaveIsDisabledUntilAProjectIsOpen) {
  ASSERT_FALSE(window_->hasProject());
  QAction *save = nullptr, *save_as = nullptr;  // File > Save and Save As, by their menu texts
  for (QAction* a : window_->findChildren<QAction*>()) {
    if (a->text() == QString::fromUtf8("&Save map, GT points and parameters…")) save = a;
    if (a->text() == QString::fromUtf8("Save map &as…")) save_as = a;
  }
  ASSERT_NE(save, nullptr);
  ASSERT_NE(save_as, nullptr);
  EXPECT_FALSE(save->isEnabled()) << "nothing to save without a project";
  EXPECT_FALSE(save_as->isEnabled());
  ASSERT_TRUE(Open()) << window_->lastError().toStdString();
  EXPECT_TRUE(save->isEnabled());
  EXPECT_TRUE(save_as->isEnabled());
}

TEST_F(StudioEditActionsTest, CtrlYRedoesAsWellAsCtrlShiftZ) {
  ASSERT_TRUE(window_->hasProject());
  window_->activateWindow();
  window_->setFocus();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_)) << "shortcuts need the window active";
  GtPointsModel* model = window_->gtModel();
  const int n0 = model->rowCount();
  model->addPoint(SomePoint());
  ASSERT_EQ(model->rowCount(), n0 + 1);
  QTest::keyClick(window_, Qt::Key_Z, Qt::ControlModifier);
  ASSERT_EQ(model->rowCount(), n0) << "Ctrl+Z undoes";
  QTest::keyClick(window_, Qt::Key_Y, Qt::ControlModifier);
  EXPECT_EQ(model->rowCount(), n0 + 1) << "Ctrl+Y redoes";
  QTest::keyClick(window_, Qt::Key_Z, Qt::ControlModifier);
  ASSERT_EQ(model->rowCount(), n0);
  QTest::keyClick(window_, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_EQ(model->rowCount(), n0 + 1) << "Ctrl+Shift+Z redoes";
  QTest::keyClick(window_, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(model->rowCount(), n0);
}

TEST_F(StudioEditActionsTest, AnEditAndItsUndoLeaveNothingToSave) {
  ASSERT_TRUE(window_->hasProject());
  QUndoStack* stack = window_->document()->undoStack();
  ASSERT_TRUE(stack->isClean());
  // A GT point placed and undone: back at the saved state.
  window_->gtModel()->addPoint(SomePoint());
  EXPECT_TRUE(window_->isWindowModified());
  stack->undo();
  EXPECT_TRUE(stack->isClean());
  EXPECT_FALSE(window_->isWindowModified());
  EXPECT_FALSE(ReopenAsksAboutUnsavedEdits()) << "an edit and its undo are no unsaved edits";
  // A point left in is asked about (the question still comes when due).
  window_->gtModel()->addPoint(SomePoint());
  EXPECT_TRUE(ReopenAsksAboutUnsavedEdits());
}

// "amcl #3" -> "amcl".
std::string PipelineOf(const std::string& layer) { return layer.substr(0, layer.rfind(" #")); }

std::uint32_t Hex(const Rgba& c) {
  const auto byte = [](float v) { return static_cast<std::uint32_t>(std::lround(v * 255.0f)); };
  return byte(c.r) << 16 | byte(c.g) << 8 | byte(c.b);
}

// The run trajectories of the map view by layer name, and the ground truth's colour.
std::map<std::string, std::uint32_t> MapColours(StudioWindow* window, std::uint32_t* gt) {
  std::map<std::string, std::uint32_t> out;
  for (const auto& t : window->mapView()->scene().trajectories) {
    if (t.name == "ground truth")
      *gt = Hex(t.color);
    else if (t.name.find(" #") != std::string::npos)
      out[t.name] = Hex(t.color);
  }
  return out;
}

TEST_F(StudioEditActionsTest, EachRunKeepsItsColourInTheMapThePlotsAndTheRunsTable) {
  ASSERT_TRUE(window_->hasProject());
  QTableView* table = window_->runsView();
  table->clearSelection();  // the latest run of each pipeline
  QTest::qWait(50);
  std::uint32_t gt = 0;
  const std::map<std::string, std::uint32_t> all = MapColours(window_, &gt);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(gt, kGroundTruthRgb);
  std::set<std::uint32_t> distinct;
  for (const auto& [name, rgb] : all) {
    EXPECT_NE(rgb, kGroundTruthRgb) << name << " has the ground truth's colour";
    EXPECT_NE(rgb, kErrorRgb) << name << " has the error vectors' colour";
    distinct.insert(rgb);
  }
  EXPECT_EQ(distinct.size(), all.size()) << "two runs shown together share a colour";
  RunsModel* runs = window_->runsModel();
  for (int row = 0; row < runs->rowCount(); ++row) {
    const RunRecord* r = runs->runAt(row);
    const std::string name = r->pipeline + " #" + std::to_string(r->id);
    if (all.count(name) == 0) continue;
    // The swatch in the runs table is the map's colour.
    table->clearSelection();
    QTest::qWait(20);
    const QVariant swatch = runs->data(runs->index(row, RunsModel::kPipeline), Qt::DecorationRole);
    EXPECT_EQ(swatch.value<QColor>().rgb() & 0xffffffu, all.at(name)) << name << " swatch";
    // Shown alone, the run keeps its colour, in the map and in the error plot.
    table->selectRow(row);
    QTest::qWait(20);
    const auto alone = MapColours(window_, &gt);
    ASSERT_EQ(alone.size(), 1u) << name;
    EXPECT_EQ(alone.begin()->second, all.at(name)) << name << " recoloured when shown alone";
    auto* view = qobject_cast<QChartView*>(window_->plots()->tabs()->widget(0));
    ASSERT_NE(view, nullptr);
    bool plotted = false;
    for (QAbstractSeries* s : view->chart()->series()) {
      auto* xy = qobject_cast<QXYSeries*>(s);
      if (xy == nullptr || xy->name().toStdString() != name) continue;
      plotted = true;
      EXPECT_EQ(xy->color().rgb() & 0xffffffu, all.at(name)) << name << " in the error plot";
    }
    EXPECT_TRUE(plotted) << name;
    EXPECT_EQ(PipelineOf(name), r->pipeline);
  }
  table->clearSelection();
}

TEST(StudioCommandLine, AProjectThatCannotBeOpenedIsReportedOnStderrNamingIt) {
  testing::TempDir home;
  const std::string missing = home.File("no-such-project");
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "offscreen");
  for (const char* name : {"HOME", "XDG_CONFIG_HOME", "XDG_DATA_HOME", "XDG_CACHE_HOME"})
    env.insert(name, QString::fromStdString(home.path().string()));
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(QStringLiteral(LOCSTUDIO_GUI), {QString::fromStdString(missing)});
  ASSERT_TRUE(p.waitForStarted());
  // The studio stays open (with its message box); the line comes on stderr.
  QByteArray err;
  const bool said = testing::WaitUntil(
      [&] {
        err += p.readAllStandardError();
        return err.contains("cannot open") && err.endsWith('\n');
      },
      30000);
  p.kill();
  p.waitForFinished();
  ASSERT_TRUE(said) << err.toStdString();
  const QString line = QString::fromUtf8(err).split('\n').filter("cannot open").value(0);
  EXPECT_TRUE(line.startsWith("locstudio: cannot open " + QString::fromStdString(missing))) << line.toStdString();
}

}  // namespace
}  // namespace locstudio
