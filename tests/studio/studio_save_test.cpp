// The studio's Save through the real main window (under Xvfb), on a fresh
// copy of the dynamic-corridor project (shortened to 10 s) per test:
//  1. an edited map saved with the project change declined leaves
//     project.yaml byte for byte and the bundled map.pgm untouched; the
//     edited map is in a new file;
//  2. confirmed, project.yaml keeps its comments and every other line byte
//     for byte, only the saved keys differ, and the project reopens with
//     the edits;
//  3. a parameter edit marks the window unsaved and quitting asks; saved as
//     a named set or into the project, it comes back on reopening;
//  4. "Export as nav2 params" writes what LoadNav2AmclParams reads back to
//     the panel's values.
// The confirmation dialog is saved to /tmp/locstudio_save_dialog.png.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QMessageBox>
#include <QPushButton>
#include <QTest>
#include <QTimer>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "engine/io/map_server.h"
#include "engine/io/nav2_params.h"
#include "engine/project/pipeline_run.h"
#include "tests/studio/dialog_clicker.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/studio/corridor_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

using testing::DialogClicker;

class StudioSaveTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new testing::TempDir;
    window_ = new StudioWindow(QString::fromStdString(tmp_->File("recovery")));
    window_->show();
    (void)QTest::qWaitForWindowExposed(window_);
  }
  static void TearDownTestSuite() {
    delete window_;
    delete tmp_;
  }

  // A fresh copy of the project per test.
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = tmp_->path() / info->name();
    ASSERT_TRUE(testing::CopyCorridorProject(dir_, 10));
    ASSERT_TRUE(Open());
  }

  std::string Read(const std::string& name) const {
    auto text = ReadFileToString((dir_ / name).string());
    return text.ok() ? *text : "(missing: " + text.status().message() + ")";
  }

  bool Open() const {
    const testing::OpenOutcome opened = testing::OpenProject(window_, dir_.string());
    window_->runManager()->cancel();  // the runs are not what these tests look at
    testing::WaitForRuns(window_);
    return opened && window_->workspace()->project_file == (dir_ / "project.yaml").string();
  }

  // A wall across the first corridor.
  static OccupancyGrid PaintWall() {
    MapDocument* doc = window_->document();
    const OccupancyGrid& map = window_->workspace()->map;
    doc->paint(MapLayer::kMap, RectCells(map, ClampedCell(map, {30.0, 0.3}), ClampedCell(map, {30.3, 2.1})),
               OccupancyGrid::kOccupied, "wall");
    return map;
  }

  static void Save() {
    QAction* save = window_->findChild<QAction*>("save");
    ASSERT_NE(save, nullptr);
    ASSERT_TRUE(save->isEnabled());
    save->trigger();
  }

  static testing::TempDir* tmp_;
  static StudioWindow* window_;
  fs::path dir_;
};

testing::TempDir* StudioSaveTest::tmp_ = nullptr;
StudioWindow* StudioSaveTest::window_ = nullptr;

TEST_F(StudioSaveTest, DecliningTheProjectChangeLeavesProjectYamlAndTheBundledMapAndWritesANewFile) {
  const std::string project = Read("project.yaml"), pgm = Read("map.pgm"), map_yaml = Read("map.yaml");
  const OccupancyGrid edited = PaintWall();
  ASSERT_TRUE(window_->document()->isModified());
  DialogClicker keep("keep_project", "/tmp/locstudio_save_dialog.png");
  Save();
  ASSERT_TRUE(keep.clicked()) << "Save asks before it changes project.yaml";
  std::printf("the dialog said:\n%s\n", qPrintable(keep.text()));
  EXPECT_TRUE(keep.text().contains("map_edited.yaml")) << keep.text().toStdString();
  EXPECT_TRUE(keep.text().contains("map.build: ground_truth (removed)")) << keep.text().toStdString();
  EXPECT_EQ(Read("project.yaml"), project) << "declined: project.yaml byte for byte";
  EXPECT_EQ(Read("map.pgm"), pgm) << "the bundled map is not replaced";
  EXPECT_EQ(Read("map.yaml"), map_yaml);
  auto saved = ReadMapServerMap((dir_ / "map_edited.yaml").string());
  ASSERT_TRUE(saved.ok()) << saved.status().ToString();
  EXPECT_EQ(saved->cells(), edited.cells()) << "the edited map is in its own file";
  EXPECT_FALSE(window_->isWindowModified());
  // A second declined save of a further edit does not overwrite a file the
  // project names, nor any file it did not write itself.
  testing::WriteText((dir_ / "map_edited_2.yaml").string(), "mine\n");
  window_->document()->paint(MapLayer::kMap, {window_->workspace()->map.width() * 10 + 10}, OccupancyGrid::kOccupied,
                             "dot");
  DialogClicker again("keep_project");
  Save();
  ASSERT_TRUE(again.clicked());
  EXPECT_EQ(Read("project.yaml"), project);
  EXPECT_EQ(Read("map_edited_2.yaml"), "mine\n");
  EXPECT_EQ(Read("map.pgm"), pgm);
}

TEST_F(StudioSaveTest, ConfirmedTheProjectKeepsItsCommentsAndOtherLinesAndReopensWithTheEdits) {
  const std::string project = Read("project.yaml"), pgm = Read("map.pgm");
  const OccupancyGrid edited = PaintWall();
  GroundTruthPoint point;
  point.stamp = window_->workspace()->StartStamp();
  point.x_m = 31.0;
  point.y_m = 1.2;
  window_->gtModel()->addPoint(point);
  const int points = window_->gtModel()->rowCount();
  DialogClicker update("update_project");
  Save();
  ASSERT_TRUE(update.clicked()) << "Save asks before it changes project.yaml";
  const std::string saved = Read("project.yaml");
  const std::vector<std::string> before = Lines(project), after = Lines(saved);
  std::vector<std::string> gone, added;
  for (const auto& l : before)
    if (std::find(after.begin(), after.end(), l) == after.end()) gone.push_back(l);
  for (const auto& l : after)
    if (std::find(before.begin(), before.end(), l) == before.end()) added.push_back(l);
  EXPECT_EQ(gone, (std::vector<std::string>{
                      "  build: ground_truth     # mapped from the simulated scans at the true poses", "  every: 10"}))
      << saved;
  ASSERT_EQ(added.size(), 4u) << saved;
  EXPECT_EQ(added[0], "  file: map_edited.yaml");
  EXPECT_EQ(added[1].rfind("  file_sha256: ", 0), 0u) << added[1];
  EXPECT_EQ(added[2], "  file: gt_points.csv");
  EXPECT_EQ(added[3].rfind("  file_sha256: ", 0), 0u) << added[3];
  // Every other line, comments included, in its order.
  std::vector<std::string> kept_before, kept_after;
  for (const auto& l : before)
    if (std::find(gone.begin(), gone.end(), l) == gone.end()) kept_before.push_back(l);
  for (const auto& l : after)
    if (std::find(added.begin(), added.end(), l) == added.end()) kept_after.push_back(l);
  EXPECT_EQ(kept_after, kept_before);
  EXPECT_EQ(Read("map.pgm"), pgm);
  EXPECT_FALSE(window_->isWindowModified());
  ASSERT_TRUE(Open());
  EXPECT_EQ(window_->workspace()->map.cells(), edited.cells()) << "the reopened map has the wall";
  EXPECT_EQ(window_->gtModel()->rowCount(), points);
  // A further edit, confirmed, goes over the project's own map_edited.yaml (staged, one commit).
  window_->document()->paint(MapLayer::kMap, {window_->workspace()->map.width() * 10 + 10}, OccupancyGrid::kOccupied,
                             "dot");
  const OccupancyGrid dotted = window_->workspace()->map;
  DialogClicker over("update_project");
  Save();
  ASSERT_TRUE(over.clicked());
  EXPECT_TRUE(over.text().contains("map_edited.yaml (replaced)")) << over.text().toStdString();
  EXPECT_FALSE(fs::exists(dir_ / "map_edited_2.yaml"));
  ASSERT_TRUE(Open());
  EXPECT_EQ(window_->workspace()->map.cells(), dotted.cells());
}

TEST_F(StudioSaveTest, AParameterEditIsUnsavedUntilSavedAsASetOrIntoTheProject) {
  ParameterPanel* params = window_->parameterPanel();
  EXPECT_FALSE(window_->isWindowModified());
  ASSERT_EQ(params->setValue("amcl", "amcl.max_particles", "1234"), "");
  EXPECT_TRUE(window_->isWindowModified()) << "a parameter edit is an unsaved edit";
  // Quitting asks; Cancel keeps the window open.
  DialogClicker cancel("Cancel");
  window_->close();
  EXPECT_TRUE(testing::WaitUntil([&] { return cancel.clicked(); }, 5000)) << "quitting asks about the parameters";
  EXPECT_TRUE(window_->isVisible());
  // Saved as a named set: nothing unsaved; the set comes back with the project.
  ASSERT_TRUE(window_->saveParametersAsSet("fewer particles"));
  EXPECT_FALSE(window_->isWindowModified());
  ASSERT_TRUE(Open());
  EXPECT_EQ(params->value("amcl", "amcl.max_particles").toStdString(), "2000") << "the project's value";
  ASSERT_TRUE(params->loadSet("fewer particles"));
  EXPECT_EQ(params->value("amcl", "amcl.max_particles").toStdString(), "1234");
  // Saved into the project: pipelines[1].params, edited in place.
  ASSERT_TRUE(Open());
  const std::string project = Read("project.yaml");
  ASSERT_EQ(params->setValue("amcl", "amcl.max_particles", "1500"), "");
  EXPECT_TRUE(window_->isWindowModified());
  DialogClicker update("update_project");
  Save();
  ASSERT_TRUE(update.clicked());
  EXPECT_TRUE(update.text().contains("pipelines[1].params.amcl.max_particles (amcl): 1500 (added)"))
      << update.text().toStdString();
  EXPECT_FALSE(window_->isWindowModified());
  std::string expected = project;
  const std::string line = "  - {name: amcl, pipeline: amcl, seed: 1, init: gt}";
  ASSERT_NE(expected.find(line), std::string::npos);
  expected.replace(expected.find(line), line.size(),
                   "  - {name: amcl, pipeline: amcl, seed: 1, init: gt, params: {amcl: {max_particles: 1500}}}");
  EXPECT_EQ(Read("project.yaml"), expected);
  ASSERT_TRUE(Open());
  EXPECT_EQ(params->currentSetLabel().toStdString(), "project");
  EXPECT_EQ(params->value("amcl", "amcl.max_particles").toStdString(), "1500");
}

TEST_F(StudioSaveTest, ExportedNav2ParamsReadBackToThePanelsValues) {
  ParameterPanel* params = window_->parameterPanel();
  ASSERT_EQ(params->setValue("amcl", "amcl.max_particles", "1777"), "");
  ASSERT_EQ(params->setValue("amcl", "amcl.laser_z_hit", "0.55"), "");
  ASSERT_EQ(params->setValue("amcl", "amcl.robot_model_type", "omnidirectional"), "");
  const std::string path = (dir_ / "amcl_nav2.yaml").string();
  const Status s = window_->exportNav2Params(QString::fromStdString(path));
  ASSERT_TRUE(s.ok()) << s.ToString();
  std::printf("%s", Read("amcl_nav2.yaml").c_str());
  // Read into the amcl pipeline's own parameters (AMCL with its motion
  // source and LiDAR odometry), at their defaults.
  const LocalizerRegistry& registry = window_->workspace()->session->registry();
  PipelineSpec fresh = params->spec("amcl");
  fresh.params.clear();
  auto read = MakeConfiguredFactory(registry, fresh);
  ASSERT_TRUE(read.ok());
  std::vector<ConfigView> read_views = (*read)->Parameters();
  const auto amcl_view = [](std::vector<ConfigView>& views) {
    return std::find_if(views.begin(), views.end(), [](const ConfigView& v) { return v.section() == "amcl"; });
  };
  ConfigView& view = *amcl_view(read_views);
  const Status loaded = LoadNav2AmclParams(path, view);
  ASSERT_TRUE(loaded.ok()) << loaded.ToString();
  EXPECT_EQ(view.GetText(*view.Find("max_particles")), "1777");
  EXPECT_EQ(view.GetText(*view.Find("laser_z_hit")), "0.55");
  EXPECT_EQ(view.GetText(*view.Find("robot_model_type")), "omnidirectional");
  auto exported = MakeConfiguredFactory(registry, params->spec("amcl"));
  ASSERT_TRUE(exported.ok());
  std::vector<ConfigView> exported_views = (*exported)->Parameters();
  const ConfigView& want = *amcl_view(exported_views);
  ASSERT_EQ(view.fields().size(), want.fields().size());
  for (std::size_t i = 0; i < want.fields().size(); ++i) {
    EXPECT_EQ(view.GetText(view.fields()[i]), want.GetText(want.fields()[i])) << want.fields()[i].info->key;
  }
  // The parameters are still the panel's unsaved edits: discard them for the next test.
  DialogClicker discard("Discard");
  ASSERT_TRUE(Open());
}

}  // namespace
}  // namespace locstudio
