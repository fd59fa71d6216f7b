// A whole tuning session as a user drives it, through the real main window
// (under Xvfb) on a copy of the dynamic-corridor project shortened to 20 s:
//   1. open: the project's pipelines run;
//   2. pin the first amcl run as the baseline;
//   3. change two amcl parameters in the panel: only amcl re-runs, its row
//      has a Δ against the baseline and names both parameters in "differs";
//   4. paint a wall (a door closed beyond the log's end) with the rectangle
//      tool: the ticked pipelines re-run on the new map revision;
//   5. place a GT point on the path: timed from the ground truth's nearest
//      pass, the runs' RMSE at GT points stays at the other points' scale;
//   6. save, declining the project change: project.yaml byte for byte, the
//      edited map and points in new files beside it; the parameters saved
//      as a named set; quit without a prompt;
//   7. reopen in a new window: the project as it was (the original map and
//      values), the set loads the tuned values; saved into the project with
//      the change confirmed (a loaded set is not the project's values, so
//      Save offers them), project.yaml differs only in that pipeline's line
//      and reopens with the values.
// With LOCSTUDIO_SCREENSHOT_DIR set, a grab of the window after each step
// goes there as session_<n>_<step>.png.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include <QPushButton>
#include <QTest>
#include <QUndoStack>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "engine/io/map_server.h"
#include "tests/studio/dialog_clicker.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/gt_points_panel.h"
#include "widgets/studio/layers_panel.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/runs_view.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

class TuningSession {
 public:
  explicit TuningSession(const fs::path& dir) : dir_(dir) {}

  std::unique_ptr<StudioWindow> OpenWindow(const std::string& recovery) {
    auto w = std::make_unique<StudioWindow>(QString::fromStdString(recovery));
    w->show();
    (void)QTest::qWaitForWindowExposed(w.get());
    const testing::OpenOutcome opened = testing::OpenProject(w.get(), dir_.string());
    EXPECT_TRUE(opened.finished);
    EXPECT_TRUE(opened.ok) << w->lastError().toStdString();
    Idle(w.get());
    return w;
  }
  static void Idle(StudioWindow* w) {
    EXPECT_TRUE(testing::WaitUntil([&] { return !w->runManager()->isBusy(); }, 180000));
    QTest::qWait(50);
  }
  void Shot(StudioWindow* w, const char* step) {
    const QString dir = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR");
    if (dir.isEmpty()) return;
    QTest::qWait(100);  // the last frame drawn
    const QString path = QString("%1/session_%2_%3.png").arg(dir).arg(++shots_).arg(step);
    EXPECT_TRUE(w->grab().save(path)) << path.toStdString();
  }
  std::string Read(const std::string& name) const {
    auto text = ReadFileToString((dir_ / name).string());
    return text.ok() ? *text : "(missing: " + text.status().message() + ")";
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  int shots_ = 0;
};

const RunRecord* Latest(const RunsModel* runs, const std::string& pipeline) {
  for (int row = runs->rowCount() - 1; row >= 0; --row) {
    if (runs->runAt(row)->pipeline == pipeline) return runs->runAt(row);
  }
  return nullptr;
}

QString Cell(const RunsModel* runs, const RunRecord* r, int column) {
  return runs->data(runs->index(runs->rowOfId(r->id), column), Qt::DisplayRole).toString();
}

TEST(StudioTuningSession, OpenTuneEditCompareSaveQuitReopen) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "corridor";
  ASSERT_TRUE(testing::CopyCorridorProject(dir, 20));
  TuningSession session(dir);
  const std::string project_yaml = session.Read("project.yaml");
  const std::string bundled_map = session.Read("map.pgm");

  // 1. Open: the project's pipelines run.
  std::unique_ptr<StudioWindow> w = session.OpenWindow(tmp.File("recovery"));
  ASSERT_TRUE(w->hasProject());
  RunsModel* runs = w->runsModel();
  ParameterPanel* params = w->parameterPanel();
  const auto ticked = params->selectedPipelines();
  ASSERT_GE(ticked.size(), 2u);
  ASSERT_EQ(runs->rowCount(), static_cast<int>(ticked.size()));
  session.Shot(w.get(), "opened");

  // 2. The first amcl run is the baseline.
  const RunRecord* baseline = Latest(runs, "amcl");
  ASSERT_NE(baseline, nullptr);
  w->runsView()->selectRow(runs->rowOfId(baseline->id));
  w->runsView()->pinAction()->trigger();
  ASSERT_EQ(runs->baseline(), baseline);

  // 3. Two amcl parameters: only amcl re-runs (debounced into one run).
  int before = runs->rowCount();
  ASSERT_EQ(params->setValue("amcl", "amcl.alpha1", "0.4"), "");
  ASSERT_EQ(params->setValue("amcl", "amcl.max_particles", "1500"), "");
  ASSERT_TRUE(testing::WaitUntil([&] { return runs->rowCount() > before; }, 180000));
  TuningSession::Idle(w.get());
  ASSERT_EQ(runs->rowCount(), before + 1) << "one run for both changes, of amcl only";
  const RunRecord* tuned = runs->runAt(before);
  EXPECT_EQ(tuned->pipeline, "amcl");
  EXPECT_TRUE(tuned->error.empty()) << tuned->error;
  EXPECT_FALSE(Cell(runs, tuned, RunsModel::kAteDelta).isEmpty()) << "Δ ATE against the pinned baseline";
  const QString differs = Cell(runs, tuned, RunsModel::kDiff);
  EXPECT_TRUE(differs.contains("alpha1") && differs.contains("max_particles")) << differs.toStdString();
  EXPECT_TRUE(w->isWindowModified()) << "parameter edits are unsaved edits";
  session.Shot(w.get(), "tuned");

  // 4. A wall painted with the rectangle tool: a door closed across the
  // corridor 3 m beyond where the log ends (the robot never sees it).
  const Workspace& ws = *w->workspace();
  const Eigen::Vector2d end = ws.ground_truth().poses().back().pose.translation().head<2>();
  const Eigen::Vector2d a = end + Eigen::Vector2d(3.0, -1.2), b = end + Eigen::Vector2d(3.3, 1.2);
  MapView* view = w->mapView();
  w->findChild<LayersPanel*>()->setTool(MapView::Tool::kRect);
  const std::uint64_t version = w->document()->version();
  before = runs->rowCount();
  QTest::mousePress(view, Qt::LeftButton, {}, view->toWidget(a).toPoint());
  QTest::mouseMove(view, view->toWidget((a + b) / 2).toPoint());
  QTest::mouseRelease(view, Qt::LeftButton, {}, view->toWidget(b).toPoint());
  w->findChild<LayersPanel*>()->setTool(MapView::Tool::kPan);
  ASSERT_NE(w->document()->version(), version) << "the rectangle painted";
  ASSERT_TRUE(testing::WaitUntil([&] { return runs->rowCount() >= before + static_cast<int>(ticked.size()); }, 180000));
  TuningSession::Idle(w.get());
  for (const std::string& name : ticked) {
    EXPECT_NE(Cell(runs, Latest(runs, name), RunsModel::kMap), "original") << name << " ran on the edited map";
  }
  session.Shot(w.get(), "wall");

  // 5. A GT point on the path, with the cursor at the start: timed from the nearest pass.
  const std::size_t points = ws.gt_points.size();
  const Eigen::Vector2d on_path = ws.ground_truth().At(ws.StartStamp() + SecondsToStamp(12.0))->translation().head<2>();
  w->gtPanel()->placeButton()->click();
  QTest::mouseClick(view, Qt::LeftButton, {}, view->toWidget(on_path).toPoint());
  w->gtPanel()->placeButton()->click();
  ASSERT_EQ(ws.gt_points.size(), points + 1);
  EXPECT_NEAR(StampToSeconds(ws.gt_points.back().stamp - ws.StartStamp()), 12.0, 0.5);
  for (const auto& r : runs->runs()) {
    if (r->result) {
      EXPECT_LT(r->metrics.gt_rmse_xy_m, 1.0) << r->pipeline << " #" << r->id;
    }
  }
  session.Shot(w.get(), "gt_point");

  // 6. Save, keeping project.yaml; the parameters as a named set; quit.
  {
    testing::DialogClicker keep("keep_project");
    ASSERT_TRUE(w->saveProject().ok()) << w->lastError().toStdString();
    EXPECT_TRUE(keep.clicked()) << "Save asks before changing project.yaml";
  }
  EXPECT_EQ(session.Read("project.yaml"), project_yaml) << "declined: project.yaml byte for byte";
  EXPECT_EQ(session.Read("map.pgm"), bundled_map) << "the bundled map is never overwritten";
  auto edited = ReadMapServerMap((dir / "map_edited.yaml").string());
  ASSERT_TRUE(edited.ok()) << "the edited map beside: " << edited.status().message();
  EXPECT_EQ(edited->cells(), ws.map.cells());
  EXPECT_TRUE(fs::exists(dir / "gt_points.csv"));
  ASSERT_TRUE(w->saveParametersAsSet("tuned"));
  EXPECT_FALSE(w->hasUnsavedEdits());
  bool asked = false;
  {
    testing::DialogClicker any("Cancel");
    w->close();
    QTest::qWait(300);
    asked = any.clicked();
  }
  EXPECT_FALSE(asked) << "nothing unsaved: quitting does not ask";
  EXPECT_FALSE(w->isVisible());
  w.reset();

  // 7. Reopen: the project as it was; the set has the tuned values.
  w = session.OpenWindow(tmp.File("recovery2"));
  ASSERT_TRUE(w->hasProject());
  params = w->parameterPanel();
  EXPECT_EQ(w->workspace()->map.cells(), w->workspace()->session->map()->cells()) << "the project's own map";
  EXPECT_NE(params->value("amcl", "amcl.alpha1").toDouble(), 0.4);
  ASSERT_TRUE(params->loadSet("tuned"));
  EXPECT_DOUBLE_EQ(params->value("amcl", "amcl.alpha1").toDouble(), 0.4);
  EXPECT_EQ(params->value("amcl", "amcl.max_particles").toStdString(), "1500");
  TuningSession::Idle(w.get());
  session.Shot(w.get(), "reopened");
  {
    testing::DialogClicker update(
        "update_project", qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR").isEmpty()
                              ? QString()
                              : qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR") + "/session_project_change.png");
    ASSERT_TRUE(w->saveProject().ok()) << w->lastError().toStdString();
    EXPECT_TRUE(update.clicked());
  }
  const std::string changed = session.Read("project.yaml");
  EXPECT_NE(changed, project_yaml);
  std::string expected = project_yaml;
  const std::string line = "  - {name: amcl, pipeline: amcl, seed: 1, init: gt}";
  ASSERT_NE(expected.find(line), std::string::npos);
  expected.replace(expected.find(line), line.size(),
                   "  - {name: amcl, pipeline: amcl, seed: 1, init: gt, params: {amcl: {max_particles: 1500, alpha1: "
                   "0.4}}}");
  EXPECT_EQ(changed, expected) << "only the amcl pipeline's line changed";
  w.reset();
  w = session.OpenWindow(tmp.File("recovery3"));
  EXPECT_EQ(w->parameterPanel()->currentSetLabel().toStdString(), "project");
  EXPECT_EQ(w->parameterPanel()->value("amcl", "amcl.max_particles").toStdString(), "1500");
}

}  // namespace
}  // namespace locstudio
