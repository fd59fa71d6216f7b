// The studio's main window (under Xvfb) on a project whose map is a real
// hybrid map: the dynamic-corridor copy (12 s, camera at 3 Hz), its grid
// built from the ground truth, its keyframe library and OctoMap built from
// the simulated camera by the engine's builders and saved as map.lsmap.
// Opened, the map shows the library's keyframes; a click on one shows it in
// the Keyframes dock; a retrieval from the camera frame at the cursor
// outlines the retrieved keyframes on the map; the 3-D view draws the
// OctoMap's voxels (and without its layer, does not).

#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QImage>
#include <QTest>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "engine/mapping/octomap_builder.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/session.h"
#include "engine/vision/keyframe_builder.h"
#include "maps/lsmap_file.h"
#include "tests/studio/corridor_project.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/keyframe_browser.h"
#include "widgets/studio/layers_panel.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

constexpr char kBuildLine[] = "  build: ground_truth     # mapped from the simulated scans at the true poses";

bool Replace(std::string* text, const std::string& from, const std::string& to) {
  const auto at = text->find(from);
  if (at == std::string::npos) return false;
  text->replace(at, from.size(), to);
  return true;
}

// The copy with its camera on, and its map.lsmap; the library's size in `keyframes`.
bool MakeHybridProject(const fs::path& dir, std::size_t* keyframes) {
  if (!testing::CopyCorridorProject(dir, 12)) return false;
  const std::string file = (dir / "project.yaml").string();
  auto text = ReadFileToString(file);
  if (!text.ok()) return false;
  std::string yaml = *text;
  if (!Replace(&yaml, "camera.enabled=false", "camera.rate=3")) return false;
  testing::WriteText(file, yaml);
  auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
  auto project = Project::Load(file, *registry);
  if (!project.ok()) return false;
  auto session = Session::Open(*project, registry, {.read_mask = false});
  if (!session.ok()) return false;
  std::shared_ptr<const Session> s(std::move(*session));
  auto log = InMemoryLogSource(std::shared_ptr<const SensorLog>(s, &s->log()));
  auto library = BuildKeyframeLibrary(*log, s->ground_truth(), KeyframeBuilderConfig{});
  if (!library.ok() || library->keyframes.size() < 5) return false;
  auto octomap = BuildOctomap(library->keyframes, OctomapConfig{});
  if (!octomap.ok() || octomap->occupied_leaves == 0) return false;
  HybridMap map;
  map.grids.emplace(kLocalizationGrid, *s->map());
  map.keyframes = std::move(library->keyframes);
  map.octomap_bt = std::move(octomap->bt);
  map.provenance.source_log_path = "simulated dynamic-corridor, 12 s";
  if (!WriteLsmap((dir / "map.lsmap").string(), map).ok()) return false;
  if (!Replace(&yaml, kBuildLine, "  file: map.lsmap")) return false;
  testing::WriteText(file, yaml);
  *keyframes = map.keyframes.size();
  return true;
}

// Pixels that differ between two images of one size.
int Differing(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return -1;
  int n = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) n += a.pixel(x, y) != b.pixel(x, y);
  }
  return n;
}

void Save(const QImage& image, const char* name) {
  const char* dir = std::getenv("LOCSTUDIO_SCREENSHOT_DIR");
  if (dir == nullptr || *dir == '\0') return;
  QDir().mkpath(dir);
  image.save(QString("%1/%2.png").arg(dir, name));
}

TEST(StudioHybridMap, KeyframesBrowseRetrieveAndTheOctomapShowsIn3D) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "hybrid";
  std::size_t library = 0;
  ASSERT_TRUE(MakeHybridProject(dir, &library));

  StudioWindow window(QString::fromStdString(tmp.File("recovery")));
  window.show();
  (void)QTest::qWaitForWindowExposed(&window);
  const testing::OpenOutcome opened = testing::OpenProject(&window, dir.string());
  ASSERT_TRUE(opened.finished);
  ASSERT_TRUE(opened.ok) << window.lastError().toStdString();
  testing::WaitForRuns(&window);

  const Workspace& ws = *window.workspace();
  ASSERT_NE(ws.hybrid_map, nullptr);
  ASSERT_EQ(ws.keyframes.size(), library) << "the markers are the library's";
  EXPECT_TRUE(ws.octomap_problem.empty()) << ws.octomap_problem;
  ASSERT_GT(ws.octomap_voxels.size(), 1000u);
  KeyframeBrowser* browser = window.keyframeBrowser();
  ASSERT_EQ(browser->keyframeCount(), static_cast<int>(library));

  // A click on a keyframe's glyph shows it in the Keyframes dock.
  const int k = static_cast<int>(library) - 2;
  const KeyframeMarker& marker = ws.keyframes[static_cast<std::size_t>(k)];
  ASSERT_EQ(marker.library_index, k);
  emit window.mapView()->clicked(marker.T_map_camera.x(), marker.T_map_camera.y());
  EXPECT_EQ(browser->selected(), k);
  EXPECT_FALSE(window.dock("Keyframes")->visibleRegion().isEmpty()) << "the dock is raised";
  EXPECT_EQ(window.timeline()->cursor(), marker.stamp);

  // Retrieval from the camera frame at the cursor: the retrieved keyframes are outlined.
  ASSERT_TRUE(browser->runQuery(KeyframeBrowser::QuerySource::kCameraAtCursor, 3));
  ASSERT_EQ(browser->hits().size(), 3u);
  // (The studio previews the camera at 1 Hz: the frame at the cursor is the last before keyframe k.)
  ASSERT_TRUE(browser->hits()[0].offset_m.has_value());
  EXPECT_LE(*browser->hits()[0].offset_m, 1.0) << "retrieved keyframe " << browser->hits()[0].index;
  int outlines = 0;
  for (const auto& t : window.mapView()->scene().trajectories) outlines += t.name == "retrieved keyframes";
  EXPECT_EQ(outlines, 3);
  Save(window.grab().toImage(), "hybrid_map_window");

  // The 3-D view: the OctoMap's voxels are drawn, and vanish with their layer.
  QAction* view_3d = window.findChild<QAction*>("view_3d");
  ASSERT_NE(view_3d, nullptr);
  view_3d->trigger();
  ASSERT_TRUE(window.mapView()->view3D());
  EXPECT_EQ(window.mapView()->scene().voxels.size(), ws.octomap_voxels.size());
  const QImage with = window.mapView()->grabFramebuffer();
  Save(with, "hybrid_map_3d");
  LayerFlags flags = window.findChild<LayersPanel*>()->layers();
  ASSERT_TRUE(flags.voxels);
  for (QCheckBox* box : window.findChild<LayersPanel*>()->findChildren<QCheckBox*>()) {
    if (box->text() == "OctoMap (3-D)") box->setChecked(false);
  }
  QApplication::processEvents();
  EXPECT_TRUE(window.mapView()->scene().voxels.empty());
  const QImage without = window.mapView()->grabFramebuffer();
  // The 12 s drive saw the first 12 m of a 60 m corridor framed whole: its
  // walls cover about 1.7 % of the view.
  EXPECT_GT(Differing(with, without), with.width() * with.height() / 100) << "the voxels cover part of the view";
  view_3d->trigger();
  EXPECT_FALSE(window.mapView()->view3D());
}

}  // namespace
}  // namespace locstudio
