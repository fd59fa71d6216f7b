// The map view's analysis layers in the main window (under Xvfb), on the
// dynamic corridor cut to 12 s with one AMCL run: ticking "error heat map"
// in the layers panel's analysis menu adds the run's heat map (bins along the path, its
// legend naming the run), ticking "map changes" adds the log's changes
// against the map, and unticking removes them; the heat map is computed
// once, not on every cursor move. With LOCSTUDIO_SCREENSHOT_DIR set, grabs
// of the window with the layers on.

#include <gtest/gtest.h>

#include <filesystem>

#include <QApplication>
#include <QAction>
#include <QTest>

#include "app/gui/studio_window.h"
#include "engine/core/file_util.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/studio/open_project.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/layers_panel.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/timeline_widget.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

// The layers panel's "analysis" menu entry named `text`.
QAction* LayerAction(StudioWindow& window, const QString& text) {
  for (QAction* a : window.findChild<LayersPanel*>()->findChildren<QAction*>()) {
    if (a->text() == text && a->isCheckable()) return a;
  }
  return nullptr;
}

TEST(StudioLayersTest, HeatMapAndMapChangesToggleInTheLayersPanel) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "corridor";
  fs::copy(fs::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/dynamic-corridor", dir);
  testing::WriteText((dir / "project.yaml").string(),
                     "schema_version: 1\nname: corridor-cut\ninput:\n  simulate: scenario.yaml\n"
                     "  set: [scenario.duration=12, camera.enabled=false]\nmap:\n  file: map.yaml\npipelines:\n"
                     "  - {name: amcl, pipeline: amcl, seed: 1, init: gt}\n");
  StudioWindow window(QString::fromStdString(tmp.File("recovery")));
  ASSERT_TRUE(testing::ShowAndOpen(&window, dir.string(), 1));
  ASSERT_TRUE(window.runsModel()->runAt(0)->result != nullptr) << window.runsModel()->runAt(0)->error;

  QAction* heat = LayerAction(window, "error heat map");
  QAction* change = LayerAction(window, "map changes");
  ASSERT_NE(heat, nullptr);
  ASSERT_NE(change, nullptr);
  EXPECT_FALSE(heat->isChecked());  // off until asked for
  EXPECT_FALSE(change->isChecked());
  const RenderScene& scene = window.mapView()->scene();
  EXPECT_TRUE(scene.cell_layers.empty());

  heat->trigger();
  QTest::qWait(50);
  ASSERT_EQ(scene.cell_layers.size(), 1u);
  const RenderScene::CellLayer& layer = scene.cell_layers[0];
  EXPECT_EQ(layer.name, "error heat map");
  EXPECT_DOUBLE_EQ(layer.cell_m, 0.5);
  // 12 s at 1 m/s: some 24 bins of 0.5 m along the corridor.
  EXPECT_GE(layer.cells.size(), 15u);
  EXPECT_LE(layer.cells.size(), 60u);
  ASSERT_FALSE(layer.legend.empty());
  EXPECT_NE(layer.legend[0].text.find("amcl #"), std::string::npos) << layer.legend[0].text;
  // Cursor moves recompose the scene, but keep the layer.
  window.timeline()->setCursor(window.timeline()->cursor() + 3'000'000'000);
  QTest::qWait(50);
  EXPECT_EQ(scene.cell_layers.size(), 1u);
  const QString shots = qEnvironmentVariable("LOCSTUDIO_SCREENSHOT_DIR");
  if (!shots.isEmpty()) {
    EXPECT_TRUE(window.grab().save(shots + "/studio_error_map.png"));
  }

  change->trigger();
  QTest::qWait(50);
  ASSERT_EQ(scene.cell_layers.size(), 2u);
  EXPECT_EQ(scene.cell_layers[1].name, "map changes");
  ASSERT_EQ(scene.cell_layers[1].legend.size(), 2u);
  EXPECT_EQ(scene.cell_layers[1].legend[0].text.rfind("appeared", 0), 0u);
  EXPECT_DOUBLE_EQ(scene.cell_layers[1].cell_m, 0.05);  // the map's cells
  if (!shots.isEmpty()) {
    EXPECT_TRUE(window.grab().save(shots + "/studio_map_changes.png"));
  }

  heat->trigger();
  QTest::qWait(50);
  ASSERT_EQ(scene.cell_layers.size(), 1u);
  EXPECT_EQ(scene.cell_layers[0].name, "map changes");
  change->trigger();
  QTest::qWait(50);
  EXPECT_TRUE(scene.cell_layers.empty());
}

}  // namespace
}  // namespace locstudio
