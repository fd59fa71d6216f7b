// The studio's Save through the real main window (under Xvfb) of a project
// whose map is an .lsmap (the dynamic-corridor copy, 10 s, its map built
// from the ground truth and stored with two keyframes): the edited map goes
// back into the .lsmap (no map_edited files, project.yaml byte for byte,
// the keyframes kept), undo then Save puts the old map back, and the
// project reopens with what was saved.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <QAction>
#include <QApplication>
#include <QTest>
#include <QUndoStack>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "engine/project/session.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/studio/corridor_project.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

constexpr char kBuildLine[] = "  build: ground_truth     # mapped from the simulated scans at the true poses";

// The copy's map, built from its ground truth, as an .lsmap with two
// synthetic keyframes, and the project naming it.
bool MakeLsmapProject(const fs::path& dir, HybridMap* out) {
  if (!testing::CopyCorridorProject(dir, 10)) return false;
  const std::string file = (dir / "project.yaml").string();
  auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
  auto project = Project::Load(file, *registry);
  if (!project.ok()) return false;
  auto session = Session::Open(*project, registry, {.read_mask = false});
  if (!session.ok()) return false;
  HybridMap map = testing::SyntheticHybridMap(5, 2);
  map.grids.clear();
  map.grids.emplace(kLocalizationGrid, *(*session)->map());
  map.annotations.mask.reset();
  if (!WriteLsmap((dir / "map.lsmap").string(), map).ok()) return false;
  auto text = ReadFileToString(file);
  if (!text.ok() || text->find(kBuildLine) == std::string::npos) return false;
  std::string yaml = *text;
  yaml.replace(yaml.find(kBuildLine), std::string(kBuildLine).size(), "  file: map.lsmap");
  testing::WriteText(file, yaml);
  *out = std::move(map);
  return true;
}

TEST(StudioLsmapSave, EditsGoBackIntoTheLsmapAndUndoThenSavePutsTheOldMapBack) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "corridor";
  HybridMap original;
  ASSERT_TRUE(MakeLsmapProject(dir, &original));
  const std::string project_text = *ReadFileToString((dir / "project.yaml").string());
  StudioWindow window(QString::fromStdString(tmp.File("recovery")));
  window.show();
  (void)QTest::qWaitForWindowExposed(&window);
  const auto open = [&] {
    const testing::OpenOutcome opened = testing::OpenProject(&window, dir.string());
    window.runManager()->cancel();
    testing::WaitForRuns(&window);
    return static_cast<bool>(opened);
  };
  ASSERT_TRUE(open());
  ASSERT_NE(window.workspace()->session->hybrid_map(), nullptr);
  const OccupancyGrid& before = *original.Grid(kLocalizationGrid);
  EXPECT_TRUE(window.workspace()->map == before);

  MapDocument* doc = window.document();
  const OccupancyGrid& map = window.workspace()->map;
  doc->paint(MapLayer::kMap, RectCells(map, ClampedCell(map, {30.0, 0.3}), ClampedCell(map, {30.3, 2.1})),
             OccupancyGrid::kOccupied, "wall");
  const OccupancyGrid edited = map;
  ASSERT_FALSE(edited == before);
  QAction* save = window.findChild<QAction*>("save");
  ASSERT_NE(save, nullptr);
  save->trigger();  // the project file names the .lsmap already: nothing to ask
  EXPECT_FALSE(window.isWindowModified());
  auto saved = ReadLsmap((dir / "map.lsmap").string());
  ASSERT_TRUE(saved.ok()) << saved.status().ToString();
  EXPECT_TRUE(*saved->Grid(kLocalizationGrid) == edited);
  EXPECT_EQ(saved->keyframes.size(), 2u);
  EXPECT_FALSE(fs::exists(dir / "map_edited.yaml"));
  EXPECT_EQ(*ReadFileToString((dir / "project.yaml").string()), project_text);

  // Undo is as for any map; saved again, the .lsmap holds the old map.
  doc->undoStack()->undo();
  EXPECT_TRUE(window.workspace()->map == before);
  save->trigger();
  saved = ReadLsmap((dir / "map.lsmap").string());
  ASSERT_TRUE(saved.ok());
  EXPECT_TRUE(*saved->Grid(kLocalizationGrid) == before);
  doc->undoStack()->redo();
  save->trigger();

  ASSERT_TRUE(open());
  EXPECT_TRUE(window.workspace()->map == edited) << "the reopened map has the wall";
  EXPECT_EQ(window.workspace()->session->hybrid_map()->keyframes.size(), 2u);
}

}  // namespace
}  // namespace locstudio
