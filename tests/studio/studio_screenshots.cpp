// studio_screenshots OUT_DIR [PROJECT]: drives the main window through its
// docks (runs with a parameter change, GT points, parameters with an
// out-of-range value, plots, a map edit) and saves window grabs as
// OUT_DIR/gui_*.png. Run under xvfb-run -a -s "-screen 0 1280x800x24".
// With an explicit PROJECT (a copy: the tool then writes param_sets.yaml
// there) it also saves a named parameter set, runs with another seed, drags
// a GT point, and, when the log has a camera, shows the keyframes layer and
// a clicked keyframe's frame in the camera dock.

#include <cstdio>

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDockWidget>
#include <QItemSelectionModel>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTabWidget>
#include <QTableView>
#include <QTest>

#include "app/gui/studio_window.h"
#include "tests/studio/event_loop_watch.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_tools.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/plots_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/runs_view.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"
#include "widgets/studio/keyframes.h"
#include <QSpinBox>

using namespace locstudio;

namespace {

void Save(StudioWindow& w, const QString& dir, const QString& name) {
  QTest::qWait(150);
  const QString path = dir + "/gui_" + name + ".png";
  const QPixmap shot = w.grab();
  shot.save(path);
  std::printf("%s %dx%d\n", qPrintable(path), shot.width(), shot.height());
}

void WaitIdle(StudioWindow& w) {
  testing::WaitUntil([&] { return !w.isLoading() && !w.runManager()->isBusy(); }, 120000);
  QTest::qWait(100);
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("locstudio-screens");
  if (argc < 2) {
    std::fprintf(stderr, "usage: studio_screenshots OUT_DIR [PROJECT]\n");
    return 2;
  }
  const QString out = argv[1];
  StudioWindow w(out + "/recovery-tmp");
  w.resize(1280, 800);
  w.show();
  (void)QTest::qWaitForWindowExposed(&w);
  Save(w, out, "empty_state");  // no project yet: the hint over the map view
  w.openProject(argc > 2 ? argv[2] : StudioWindow::defaultProjectPath());
  WaitIdle(w);
  if (!w.hasProject()) {
    std::fprintf(stderr, "open failed: %s\n", qPrintable(w.lastError()));
    return 1;
  }
  const Workspace& ws = *w.workspace();
  // A parameter change and its re-run: the runs table gets deltas.
  w.parameterPanel()->setValue("amcl", "amcl.laser_likelihood_max_dist", "0.5");
  WaitIdle(w);
  // GT points along the ground truth, a little off as a survey would be.
  for (int i = 1; i <= 6; ++i) {
    const auto& p = ws.ground_truth()[ws.ground_truth().size() * static_cast<std::size_t>(i) / 7];
    GroundTruthPoint g;
    g.stamp = p.stamp;
    g.x_m = p.pose.translation().x() + 0.05 * (i % 3);
    g.y_m = p.pose.translation().y() - 0.04 * (i % 2);
    g.yaw_rad = p.pose.ToPose2().yaw();
    w.gtModel()->addPoint(g);
  }
  w.timeline()->setCursor(ws.StartStamp() + SecondsToStamp(40.0));
  const bool own_copy = argc > 2;
  if (own_copy) {
    // A named set with another seed, run: the runs table names the set and seed.
    w.parameterPanel()->seedBox()->setValue(5);
    w.parameterPanel()->setValue("amcl", "amcl.max_particles", "1200");
    w.parameterPanel()->saveSet("fewer particles");
    WaitIdle(w);
    w.rerun(false);
    WaitIdle(w);
  }
  // Overlay the first and the re-run amcl trajectories.
  QTableView* runs = w.runsView();
  runs->selectionModel()->clearSelection();
  for (int row = 0; row < w.runsModel()->rowCount(); ++row) {
    if (w.runsModel()->runAt(row)->pipeline == "amcl") {
      runs->selectionModel()->select(w.runsModel()->index(row, 0),
                                     QItemSelectionModel::Select | QItemSelectionModel::Rows);
    }
  }
  QTest::qWait(200);
  Save(w, out, "main");
  w.dock("Runs")->raise();
  Save(w, out, "runs");
  w.dock("GT points")->raise();
  Save(w, out, "gt_points");
  w.dock("Parameters")->raise();
  w.parameterPanel()->setFilter("laser");
  w.parameterPanel()->setValue("amcl", "amcl.laser_z_hit", "1.7");
  Save(w, out, "parameters");
  w.parameterPanel()->setFilter("");
  w.plots()->tabs()->setCurrentIndex(0);
  Save(w, out, "plots_error");
  w.plots()->tabs()->setCurrentIndex(1);
  Save(w, out, "plots_cdf");
  w.plots()->tabs()->setCurrentIndex(2);
  Save(w, out, "plots_health");
  // Timeline later in the log, zoomed in on the robot: particles and scan.
  runs->selectionModel()->clearSelection();
  w.timeline()->setCursor(ws.StartStamp() + SecondsToStamp(75.0));
  QTest::qWait(100);
  const auto robot = ws.ground_truth().At(w.timeline()->cursor());
  if (robot) {
    MapView* v = w.mapView();
    const QPointF c = v->toWidget(robot->translation().head<2>());
    v->zoomBy(0.25, c);
  }
  Save(w, out, "timeline_zoom");
  // A map edit: a wall painted across corridor 1, and a masked area.
  MapDocument* doc = w.document();
  const OccupancyGrid& map = ws.map;
  doc->paint(MapLayer::kMap, LineCells(map, ClampedCell(map, {20.0, 0.1}), ClampedCell(map, {20.0, 1.6}), 1),
             OccupancyGrid::kOccupied, "wall");
  doc->paint(MapLayer::kMask, RectCells(map, ClampedCell(map, {24.0, -0.5}), ClampedCell(map, {27.0, 3.0})),
             OccupancyGrid::kOccupied, "mask");
  w.timeline()->setCursor(ws.StartStamp() + SecondsToStamp(19.0));
  w.mapView()->fitView();
  QTest::qWait(100);
  w.mapView()->zoomBy(0.18, w.mapView()->toWidget({22.5, 1.2}));
  Save(w, out, "map_edit");
  WaitIdle(w);
  // The first run (#1) pinned as the baseline, then amcl over three seeds:
  // the runs table's Δ and diff columns against it, the error plot's band.
  w.runsView()->setCurrentIndex(w.runsModel()->index(w.runsModel()->rowOfId(1), RunsModel::kId));
  runs->selectionModel()->clearSelection();
  w.runsView()->pinCurrent();
  w.parameterPanel()->setSelectedPipelines({"amcl"});
  w.runOverSeeds(3);
  WaitIdle(w);
  w.parameterPanel()->setSelectedPipelines(w.parameterPanel()->pipelines());
  w.dock("Runs")->raise();
  w.plots()->tabs()->setCurrentIndex(0);
  Save(w, out, "runs_baseline_seeds");
  if (own_copy && !ws.keyframes.empty()) {
    // Keyframes of the camera; a click on one shows its frame in the camera dock.
    w.mapView()->fitView();
    QTest::qWait(150);
    const KeyframeMarker& k = ws.keyframes[ws.keyframes.size() / 3];
    w.mapView()->zoomBy(0.3, w.mapView()->toWidget(k.T_map_camera.translation()));
    QTest::qWait(100);
    QTest::mouseClick(w.mapView(), Qt::LeftButton, {}, w.mapView()->toWidget(k.T_map_camera.translation()).toPoint());
    Save(w, out, "keyframes_camera");
  }
  // The window shrunk to 1024 x 700 and back: the bottom docks' height comes back.
  w.mapView()->fitView();
  w.resize(1024, 700);
  QTest::qWait(300);
  Save(w, out, "resized_small");
  w.resize(1280, 800);
  QTest::qWait(300);
  Save(w, out, "resized_back");
  // The Help menu's dialogs.
  for (const char* name : {"help_shortcuts", "help_guide", "help_about"}) {
    w.findChild<QAction*>(name)->trigger();
    QTest::qWait(200);
    for (QWidget* d : QApplication::topLevelWidgets()) {
      if (d == &w || !d->isVisible() || !qobject_cast<QDialog*>(d)) continue;
      const QString path = out + "/gui_" + name + ".png";
      d->grab().save(path);
      std::printf("%s %dx%d\n", qPrintable(path), d->width(), d->height());
      d->close();
    }
    QTest::qWait(100);
  }
  if (own_copy && !ws.gt_points.empty()) {
    // Compare the two sets (the dialog's text, as in the Compare… button).
    std::printf("compare project vs fewer particles:\n%s\n",
                qPrintable(w.parameterPanel()->compareSets("project", "fewer particles")));
  }
  return 0;
}
