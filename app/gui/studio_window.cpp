#include "app/gui/studio_window.h"

#include <algorithm>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QGuiApplication>
#include <QInputDialog>
#include <QLineEdit>
#include <QMessageBox>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QStatusBar>
#include <QTableView>
#include <QTime>
#include <QTimer>
#include <QUndoStack>

#include "app/gui/grid_cache.h"
#include "app/gui/recovery_store.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "engine/project/project.h"
#include "widgets/studio/analysis_cache.h"
#include "widgets/studio/batch_command.h"
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/keyframe_browser.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/gt_points_panel.h"
#include "widgets/studio/layers_panel.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/plots_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/runs_view.h"
#include "widgets/studio/scene_composer.h"
#include "widgets/studio/reloc_explainer.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

StudioWindow::StudioWindow(const QString& recovery_dir, QWidget* parent)
    : QMainWindow(parent),
      registry_(std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry())),
      cache_(std::make_unique<OccupancyGridCache>()),
      analysis_(std::make_unique<AnalysisLayerCache>()),
      recovery_(std::make_unique<RecoveryStore>(recovery_dir)),
      doc_(new MapDocument(this)),
      map_(new MapView(this)),
      layers_(new LayersPanel(this)),
      timeline_(new TimelineWidget(this)),
      params_(new ParameterPanel(this)),
      gt_model_(new GtPointsModel(this)),
      gt_panel_(new GtPointsPanel(gt_model_, this)),
      runs_model_(new RunsModel(this)),
      runs_view_(new RunsView(runs_model_, this)),
      plots_(new PlotsPanel(this)),
      camera_(new CameraPanel(this)),
      keyframes_(new KeyframeBrowser(this)),
      log_(new QPlainTextEdit(this)),
      runner_(new RunManager(this)),
      progress_(new QProgressBar(this)),
      hover_(new QLabel(this)),
      autosave_(new QTimer(this)) {
  setWindowTitle("locstudio");
  setCentralWidget(map_);
  map_->setDocument(doc_);
  layers_->setUndoStack(doc_->undoStack());
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(2000);
  progress_->setMaximumWidth(220);
  progress_->setRange(0, 1000);
  progress_->hide();
  statusBar()->addWidget(hover_, 1);
  statusBar()->addPermanentWidget(progress_);
  buildDocks();
  buildMenus();
  buildEmptyState();
  wireMapView();
  wireEdits();
  wireRuns();
  autosave_->setInterval(20000);
  connect(autosave_, &QTimer::timeout, this, &StudioWindow::autosaveNow);
  autosave_->start();
  resize(1280, 800);
}

StudioWindow::~StudioWindow() {
  stopReport();
  // Children outlive the members: stop their signals reaching this window.
  doc_->undoStack()->disconnect(this);
  doc_->disconnect(this);
  runner_->disconnect(this);
  timeline_->disconnect(this);
  runner_->cancel();
}

// The map view: hover read-out, GT points placed, dragged and turned, keyframes clicked.
void StudioWindow::wireMapView() {
  connect(map_, &MapView::hovered, this, [this](double x, double y, bool on_map, int value) {
    hover_->setText(on_map ? tr("x %1 m  y %2 m  cell %3")
                                 .arg(x, 0, 'f', 2)
                                 .arg(y, 0, 'f', 2)
                                 .arg(value == -1 ? tr("unknown") : QString::number(value))
                           : tr("x %1 m  y %2 m  (outside the map)").arg(x, 0, 'f', 2).arg(y, 0, 'f', 2));
  });
  connect(map_, &MapView::renderFailed, this, [this](const QString& m) { showError(tr("Map view"), m); });
  // Timed from the nearest pass of the panel's reference (the cursor only without one).
  connect(map_, &MapView::gtPointPlaced, this, [this](double x, double y, double yaw, bool has_yaw) {
    gt_model_->placePoint(x, y, yaw, has_yaw, timeline_->cursor());
  });
  connect(map_, &MapView::gtPointMoved, this, [this](int row, double x, double y) { gt_model_->movePoint(row, x, y); });
  connect(map_, &MapView::gtPointTurned, this, [this](int row, double yaw) { gt_model_->setHeading(row, yaw); });
  connect(keyframes_, &KeyframeBrowser::keyframeSelected, this, [this] { refreshScene(); });
  connect(keyframes_, &KeyframeBrowser::queryChanged, this, [this](const std::vector<int>& found) {
    QStringList names;
    for (std::size_t i = 0; i < found.size(); ++i) {
      names << tr("%1 (%2)").arg(found[i] + 1).arg(keyframes_->hits()[i].distance, 0, 'f', 3);
    }
    logMessage(tr("retrieval, %1: keyframes %2").arg(keyframes_->statusText(), names.join(", ")));
    refreshScene();
  });
  connect(map_, &MapView::clicked, this, [this](double x, double y) {
    if (!ws_ || !layers_->layers().keyframes || ws_->keyframes.empty()) return;
    const double radius = 12.0 * map_->scene().view_2d.m_per_px * map_->devicePixelRatioF();
    const int k = NearestKeyframe(ws_->keyframes, {x, y}, std::max(radius, 0.15));
    if (k < 0) return;
    const KeyframeMarker& marker = ws_->keyframes[static_cast<std::size_t>(k)];
    if (marker.library_index >= 0) {  // the map's library: the browser shows it
      keyframes_->select(marker.library_index);
      dock(tr("Keyframes"))->raise();
      if (marker.stamp < ws_->StartStamp() || marker.stamp > ws_->EndStamp()) return;  // built from another log
    }
    timeline_->setCursor(marker.stamp);
    camera_->setCursor(marker.stamp);
    dock(tr("Camera"))->raise();
    logMessage(tr("keyframe %1 at %2 s").arg(k + 1).arg(StampToSeconds(marker.stamp - ws_->StartStamp()), 0, 'f', 2));
  });
}

// Tools, GT points, map edits and their undo, the timeline cursor.
void StudioWindow::wireEdits() {
  gt_panel_->setRunsModel(runs_model_);  // the runs a point can be timed from
  auto apply_tool = [this] {
    map_->setTool(layers_->tool());
    map_->setPaint(layers_->paintLayer(), layers_->paintValue(), layers_->brushRadius());
    const QSignalBlocker block(gt_panel_->placeButton());
    gt_panel_->placeButton()->setChecked(layers_->tool() == MapView::Tool::kPlaceGtPoint);
  };
  connect(layers_, &LayersPanel::toolChanged, this, apply_tool);
  connect(layers_, &LayersPanel::layersChanged, this, &StudioWindow::refreshScene);
  connect(gt_panel_, &GtPointsPanel::placeToggled, this,
          [this](bool on) { layers_->setTool(on ? MapView::Tool::kPlaceGtPoint : MapView::Tool::kPan); });
  connect(gt_panel_, &GtPointsPanel::message, this, &StudioWindow::logMessage);
  connect(gt_model_, &GtPointsModel::pointsChanged, this, &StudioWindow::onGtPointsChanged);
  connect(doc_, &MapDocument::changed, this, [this] {
    autosave_dirty_ = true;
    refreshScene();
  });
  // Undo covers GT-point edits too (one stack, in the order they were made);
  // only map and mask changes re-run the pipelines.
  gt_model_->setUndoStack(doc_->undoStack());
  connect(doc_->undoStack(), &QUndoStack::indexChanged, this, [this] {
    if (doc_->version() != run_map_version_) rerun(true);
  });
  connect(doc_->undoStack(), &QUndoStack::cleanChanged, this, &StudioWindow::updateModified);
  connect(timeline_, &TimelineWidget::cursorChanged, this, [this](long long t) {
    gt_panel_->setCursorStamp(t);
    plots_->setCursor(t);
    camera_->setCursor(t);
    keyframes_->setCursor(t);
    refreshScene();
  });
  connect(timeline_, &TimelineWidget::relocAttemptClicked, this, [this](int index) { showRelocAttempt(index); });
}

// Parameters and runs: re-runs on a change, progress, results, failures,
// cancels, the selection and the baseline.
void StudioWindow::wireRuns() {
  connect(params_, &ParameterPanel::setsChanged, this, [this] {
    if (Status s = saveParameterSets(); !s.ok())
      showError(tr("Parameter sets"), QString::fromStdString(s.message()));
    else
      logMessage(tr("parameter sets saved to %1").arg(QString::fromStdString(ParameterSetsPath(*ws_))));
    updateModified();
  });
  connect(params_, &ParameterPanel::parametersChanged, this, [this] {
    updateModified();  // parameter edits are unsaved edits too
    rerun(true);
  });
  connect(runner_, &RunManager::activeChanged, this, [this](int active) {
    if (active == 0) {
      progress_->hide();
      statusBar()->clearMessage();
      return;
    }
    progress_->setFormat(tr("running %n pipeline(s)", nullptr, active) + " %p%");
    progress_->show();
  });
  connect(runner_, &RunManager::progressChanged, this, [this](double f, int active) {
    progress_->setValue(static_cast<int>(f * 1000));
    progress_->setFormat(tr("running %n pipeline(s)", nullptr, active) + " %p%");
  });
  connect(runner_, &RunManager::runFinished, this, &StudioWindow::onRunFinished);
  connect(runner_, &RunManager::runFailed, this, [this](std::shared_ptr<RunRecord> record) {
    logMessage(tr("%1 #%2 failed: %3")
                   .arg(QString::fromStdString(record->pipeline))
                   .arg(record->id)
                   .arg(QString::fromStdString(record->error)));
    runs_model_->addRun(std::move(record));
    runs_view_->scrollToBottom();
  });
  connect(runner_, &RunManager::runCancelled, this, [this](int id, const QString& pipeline, const QString& why) {
    if (why != tr("superseded")) run_keys_.erase(pipeline.toStdString());  // not run: runs again next time
    logMessage(id > 0 ? tr("%1 #%2 %3").arg(pipeline).arg(id).arg(why) : tr("%1 %2").arg(pipeline, why));
  });
  connect(runs_view_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    selection_mark_ = 0;  // runs finish out of launch order: the highest id, not the last row's
    for (const auto& r : runs_model_->runs()) selection_mark_ = std::max(selection_mark_, r->id);
    refreshViews();
  });
  connect(runs_view_, &RunsView::baselineChanged, this, [this](int id) {
    logMessage(id == 0 ? tr("baseline unpinned") : tr("run #%1 pinned as the baseline").arg(id));
    refreshViews();
  });
}

void StudioWindow::buildDocks() {
  auto add = [this](const QString& title, QWidget* w, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title);
    d->setWidget(w);
    addDockWidget(area, d);
    return d;
  };
  // Scrolled rather than tall: the left column's height would otherwise
  // hold the bottom docks down when the window is short.
  auto* layers_scroll = new QScrollArea(this);
  layers_scroll->setWidget(layers_);
  layers_scroll->setWidgetResizable(true);
  layers_scroll->setFrameShape(QFrame::NoFrame);
  layers_scroll->setMinimumWidth(layers_->minimumSizeHint().width());
  add(tr("Layers"), layers_scroll, Qt::LeftDockWidgetArea);
  add(tr("Camera"), camera_, Qt::LeftDockWidgetArea);
  auto* params = add(tr("Parameters"), params_, Qt::RightDockWidgetArea);
  auto* gt = add(tr("GT points"), gt_panel_, Qt::RightDockWidgetArea);
  tabifyDockWidget(params, gt);
  auto* keyframes_scroll = new QScrollArea(this);  // scrolled, as the layers: it must not hold the bottom docks down
  keyframes_scroll->setWidget(keyframes_);
  keyframes_scroll->setWidgetResizable(true);
  keyframes_scroll->setFrameShape(QFrame::NoFrame);
  tabifyDockWidget(gt, add(tr("Keyframes"), keyframes_scroll, Qt::RightDockWidgetArea));
  params->raise();
  auto* timeline = add(tr("Timeline"), timeline_, Qt::BottomDockWidgetArea);
  auto* runs = add(tr("Runs"), runs_view_, Qt::BottomDockWidgetArea);
  auto* plots = add(tr("Plots"), plots_, Qt::BottomDockWidgetArea);
  auto* log = add(tr("Log"), log_, Qt::BottomDockWidgetArea);
  splitDockWidget(timeline, runs, Qt::Vertical);  // the timeline spans the bottom, above runs | plots
  splitDockWidget(runs, plots, Qt::Horizontal);
  tabifyDockWidget(runs, log);
  runs->raise();
  timeline->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  // The timeline sets its own height: a slim strip, taller while the consensus lane shows.
  timeline->setTitleBarWidget(new QWidget(timeline));  // a slim strip: no title bar
  applyDockProportions();
  default_layout_ = saveState();  // View > Reset layout goes back to this
}

QDockWidget* StudioWindow::dock(const QString& name) const { return findChild<QDockWidget*>(name); }

void StudioWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open project…"), QKeySequence::Open, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open project"), project_path_,
                                                   tr("Projects (project.yaml scenario.yaml)"));
    if (!p.isEmpty()) openProject(p);
  });
  open->setObjectName("open_project");
  QAction* create =
      file->addAction(tr("&New project from log + map…"), QKeySequence::New, this, [this] { newProject(); });
  create->setObjectName("new_project");
  recent_menu_ = file->addMenu(tr("Open &recent"));
  refreshRecentMenu();
  file->addSeparator();
  // Save and Save As have nothing to save until a project is open (adoptWorkspace enables them).
  QAction* save = file->addAction(tr("&Save map, GT points and parameters…"), QKeySequence::Save, this, [this] {
    if (Status s = saveProject(); !s.ok() && s.code() != StatusCode::kCancelled)
      showError(tr("Save"), QString::fromStdString(s.message()));
  });
  save->setObjectName("save");
  QAction* save_as = file->addAction(tr("Save map &as…"), QKeySequence::SaveAs, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Save map as"), "map.yaml", tr("map_server YAML (*.yaml)"));
    if (p.isEmpty()) return;
    if (Status s = saveProject(p); !s.ok() && s.code() != StatusCode::kCancelled)
      showError(tr("Save"), QString::fromStdString(s.message()));
  });
  save_as->setObjectName("save_as");
  QAction* save_set = file->addAction(tr("Save parameters as &set…"), this, [this] { (void)saveParametersAsSet(); });
  save_set->setObjectName("save_parameter_set");
  QAction* nav2 = file->addAction(tr("Export as &nav2 params…"), this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Export as nav2 params"), "amcl_params.yaml",
                                                   tr("nav2 params YAML (*.yaml)"));
    if (p.isEmpty()) return;
    if (Status s = exportNav2Params(p); !s.ok())
      showError(tr("Export as nav2 params"), QString::fromStdString(s.message()));
  });
  nav2->setObjectName("export_nav2");
  QAction* report = file->addAction(tr("Export &report…"), this, [this] { (void)exportReport(); });
  file->addAction(tr("Open s&tudy…"), this, [this] {
    const QString dir =
        QFileDialog::getExistingDirectory(this, tr("Open a study folder (locstudio-batch study --out)"));
    if (!dir.isEmpty()) (void)openStudy(dir);
  });
  report->setObjectName("export_report");
  for (QAction* a : {save, save_as, save_set, nav2, report}) {
    a->setEnabled(false);
    save_actions_.push_back(a);
  }
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
  // Ctrl+Y as well as the platform's redo keys (Ctrl+Shift+Z here).
  QList<QKeySequence> redo_keys = QKeySequence::keyBindings(QKeySequence::Redo);
  if (!redo_keys.contains(QKeySequence(Qt::CTRL | Qt::Key_Y))) redo_keys.append(QKeySequence(Qt::CTRL | Qt::Key_Y));
  redo->setShortcuts(redo_keys);
  undo->setProperty("shortcut_name", tr("Undo"));
  redo->setProperty("shortcut_name", tr("Redo"));
  edit->addAction(undo);
  edit->addAction(redo);
  QMenu* run = menuBar()->addMenu(tr("&Run"));
  run->addAction(tr("Re-run selected pipelines"), QKeySequence(Qt::Key_F5), this, [this] { rerun(false, true); });
  run->addAction(tr("Run over N &seeds…"), this, [this] {
    bool ok = false;
    const int n = QInputDialog::getInt(this, tr("Run over seeds"), tr("Seeds (from each pipeline's seed on):"), 5, 2,
                                       100, 1, &ok);
    if (ok) runOverSeeds(n);
  });
  run->addAction(tr("Cancel"), QKeySequence(Qt::Key_Escape), runner_, &RunManager::cancel);
  run->addSeparator();
  run->addAction(runs_view_->pinAction());
  run->addAction(runs_view_->unpinAction());
  run->addAction(runs_view_->compareAction());
  run->addSeparator();
  run->addAction(tr("Copy &batch command"), this, [this] { (void)copyBatchCommand(); });
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(tr("Fit map"), QKeySequence(Qt::Key_Home), map_, &MapView::fitView);
  QAction* view_3d = view->addAction(tr("&3-D view"), QKeySequence(Qt::Key_F3));
  view_3d->setObjectName("view_3d");
  view_3d->setCheckable(true);
  view_3d->setToolTip(
      tr("The map, runs and OctoMap from an orbit camera: drag to orbit, Shift-drag to move, wheel to zoom"));
  connect(view_3d, &QAction::toggled, this, [this](bool on) {
    map_->setView3D(on);
    logMessage(on ? tr("3-D view: %1 OctoMap voxels").arg(ws_ ? ws_->octomap_voxels.size() : 0) : tr("2-D view"));
  });
  view->addAction(tr("&Reset layout"), this, &StudioWindow::resetLayout)->setObjectName("reset_layout");
  view->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
  buildHelpMenu();
}

void StudioWindow::logMessage(const QString& text) {
  last_log_line_ = text;
  log_->appendPlainText(QTime::currentTime().toString("HH:mm:ss ") + text);
  statusBar()->showMessage(text, 5000);
}

void StudioWindow::showError(const QString& title, const QString& message) {
  last_error_ = message;
  logMessage(title + ": " + message);
  // Window-modal and non-blocking: the event loop (and unsaved edits) carry on.
  auto* box = new QMessageBox(QMessageBox::Warning, title, message, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

std::vector<const RunRecord*> StudioWindow::displayedRuns() const {
  std::vector<const RunRecord*> out = runs_view_->selectedRuns();
  const bool selected = !out.empty();
  const auto shown = [&](const RunRecord* r) { return std::find(out.begin(), out.end(), r) != out.end(); };
  // The latest run of each pipeline that has a result, newest first: all
  // of them with nothing selected, else those newer than the selection (a
  // re-run made while comparing is drawn too).
  const auto& runs = runs_model_->runs();
  std::vector<std::string> seen;
  for (auto it = runs.rbegin(); it != runs.rend(); ++it) {
    const RunRecord* r = it->get();
    if (!r->result || std::find(seen.begin(), seen.end(), r->pipeline) != seen.end())
      continue;  // failed: its row says why
    seen.push_back(r->pipeline);
    if ((!selected || r->id > selection_mark_) && !shown(r)) out.push_back(r);
  }
  if (const RunRecord* b = runs_model_->baseline(); b && b->result && !shown(b)) out.push_back(b);
  return out;
}

void StudioWindow::refreshViews() {
  const auto runs = displayedRuns();
  gt_panel_->setRuns(runs);
  // One colour per run shown, the same in the map view, the plots and the runs table.
  const std::vector<std::uint32_t> rgb = ShownRunColors(ws_.get(), runs);
  std::map<int, std::uint32_t> rgb_by_id;
  for (std::size_t i = 0; i < runs.size(); ++i) rgb_by_id[runs[i]->id] = rgb[i];
  runs_model_->setShownColors(std::move(rgb_by_id));
  plots_->setRuns(runs, ws_ ? ws_->StartStamp() : 0, rgb);
  showRunHealth(runs);
  refreshScene();
}

// The camera dock's overlay and the timeline's health lane follow one run:
// the first shown with visual steps (features kept), else the first shown.
void StudioWindow::showRunHealth(const std::vector<const RunRecord*>& runs) {
  const RunRecord* health = nullptr;
  for (const RunRecord* r : runs) {
    if (r->result && !r->result->features.empty()) {
      health = r;
      break;
    }
  }
  if (health == nullptr && !runs.empty() && runs.front()->result) health = runs.front();
  const QString name =
      health ? QStringLiteral("%1 #%2").arg(QString::fromStdString(health->pipeline)).arg(health->id) : QString();
  const bool visual = health != nullptr && !health->result->features.empty();
  camera_->setRun(visual ? health->result.get() : nullptr, name);
  static const std::vector<StepDiagnostics> kNone;
  timeline_->healthLane()->setHealth(health ? health->result->diagnostics : kNone, name);
  // The crowd-aware lane follows the first shown run of the consensus filter.
  const RunRecord* consensus = nullptr;
  for (const RunRecord* r : runs) {
    const auto has_mode = [](const StepDiagnostics& d) { return d.consensus_mode >= 0; };
    if (consensus == nullptr && r->result &&
        std::any_of(r->result->diagnostics.begin(), r->result->diagnostics.end(), has_mode)) {
      consensus = r;
    }
  }
  static const Trajectory kNoGroundTruth;
  timeline_->setConsensusRun(
      consensus ? consensus->result.get() : nullptr, ws_ ? ws_->ground_truth() : kNoGroundTruth,
      consensus ? QStringLiteral("%1 #%2").arg(QString::fromStdString(consensus->pipeline)).arg(consensus->id)
                : QString());
  showRelocRun(runs);
}

void StudioWindow::refreshScene() {
  SceneInputs in;
  in.workspace = ws_.get();
  if (ws_) {
    in.display_grid = cache_->Display(ws_->map, ws_->mask, doc_->version());
    in.grid_version = cache_->display_version;
  }
  in.runs = displayedRuns();
  in.cursor = timeline_->cursor();
  in.layers = layers_->layers();
  if (ws_) {
    in.cell_layers =
        &analysis_->Layers(ws_.get(), &ws_->map, doc_->version(), in.runs.empty() ? nullptr : in.runs.front(),
                           in.layers.error_map, in.layers.map_changes);
  }
  in.highlighted_keyframe = camera_->shownStamp();
  in.selected_library_keyframe = keyframes_->selected();
  for (const KeyframeQueryHit& h : keyframes_->hits()) in.retrieved_keyframes.push_back(h.index);
  // An open relocalization explainer highlights its attempt's retrieved keyframes.
  if (reloc_explainer_ != nullptr && reloc_explainer_->isVisible()) {
    for (const RelocMatch& m : reloc_explainer_->attempt().observation.top)
      in.retrieved_keyframes.push_back(m.keyframe);
  }
  ComposeScene(in, &map_->scene());
  map_->refresh();
}

void StudioWindow::onRunFinished(std::shared_ptr<RunRecord> record) {
  if (!ws_) return;
  UpdateGtPointMetrics(*record, *ws_->session, ws_->gt_points);  // points may have changed during the run
  logMessage(tr("%1 #%2 finished: ATE %3 m, %4 s")
                 .arg(QString::fromStdString(record->pipeline))
                 .arg(record->id)
                 .arg(record->metrics.ate_rmse_m, 0, 'f', 3)
                 .arg(record->metrics.wall_s, 0, 'f', 2));
  runs_model_->addRun(std::move(record));
  runs_view_->scrollToBottom();
  refreshViews();
}

void StudioWindow::onGtPointsChanged() {
  if (!ws_) return;
  autosave_dirty_ = true;
  // Finished runs whose figures change are marked in the runs table and named in the log.
  const std::vector<int> changed = runs_model_->recomputeGtPoints(
      [this](RunRecord& r) { UpdateGtPointMetrics(r, *ws_->session, ws_->gt_points); }, QTime::currentTime());
  if (!changed.empty()) {
    QStringList ids;
    for (int id : changed) ids << QString("#%1").arg(id);
    logMessage(tr("GT points changed: recomputed point metrics of runs %1").arg(ids.join(", ")));
  }
  refreshViews();
}

namespace {

// What a run depends on besides the log: its spec and the map version.
std::string RunKey(const PipelineSpec& spec, std::uint64_t map_version) {
  std::string key = spec.pipeline + "\nseed " + std::to_string(spec.seed) + "\ninit " + spec.init + "\nmap " +
                    std::to_string(map_version);
  for (const ParamSetting& p : spec.params) key += "\n" + p.section + "." + p.key + "=" + p.value;
  return key;
}

}  // namespace

void StudioWindow::rerun(bool debounce, bool all) {
  if (!ws_ || loading_) return;
  saveTicks();
  std::vector<RunRequest> requests;
  run_map_version_ = doc_->version();
  const std::string set = params_->currentSetLabel().toStdString();
  for (const std::string& name : params_->selectedPipelines()) {
    RunRequest r;
    r.session = ws_->session;
    r.spec = params_->spec(name);
    const std::string key = RunKey(r.spec, doc_->version());
    if (!all && run_keys_.count(name) > 0 && run_keys_[name] == key) continue;  // unchanged: its run stands
    run_keys_[name] = key;
    r.parameter_set = set;
    r.assignments = params_->assignments(name);
    r.map = cache_->Snapshot(ws_->map, ws_->mask, doc_->version());
    r.map_revision = doc_->revisionLabel();
    r.gt_points = ws_->gt_points;
    requests.push_back(std::move(r));
  }
  if (requests.empty()) return;
  QStringList names;
  for (const RunRequest& r : requests) names << QString::fromStdString(r.spec.name);
  logMessage(tr("running %1").arg(names.join(", ")));
  if (debounce)
    runner_->schedule(std::move(requests));
  else
    runner_->startNow(std::move(requests));
}

void StudioWindow::runOverSeeds(int seeds) {
  if (!ws_ || loading_ || seeds < 1) return;
  for (const std::string& name : params_->selectedPipelines()) {
    std::vector<RunRequest> requests;
    for (int k = 0; k < seeds; ++k) {
      RunRequest r;
      r.session = ws_->session;
      r.spec = params_->spec(name);
      r.spec.seed += static_cast<std::uint64_t>(k);  // the one run path, with the seed changed
      r.parameter_set = params_->currentSetLabel().toStdString();
      r.assignments = params_->assignments(name);
      r.map = cache_->Snapshot(ws_->map, ws_->mask, doc_->version());
      r.map_revision = doc_->revisionLabel();
      r.gt_points = ws_->gt_points;
      requests.push_back(std::move(r));
    }
    logMessage(tr("running %1 over seeds %2-%3")
                   .arg(QString::fromStdString(name))
                   .arg(requests.front().spec.seed)
                   .arg(requests.back().spec.seed));
    runner_->runSeeds(std::move(requests));
  }
}

QString StudioWindow::copyBatchCommand(const QString& save_as) {
  if (!ws_) return {};
  BatchCommandInputs in;
  in.project_file = ws_->project_file;
  in.log_path = ws_->session->project().input.log;
  in.map_path = ws_->map_path;
  in.masked = MaskedCellCount(ws_->mask) > 0;
  const QString label = params_->currentSetLabel();
  if (!ws_->project_file.empty() && label != "project") {
    // The batch tool reads the sets from param_sets.yaml: the current values must be one of them.
    QString name = label.endsWith('*') || label == "default" ? save_as : label;
    if (name.isEmpty()) {
      bool ok = false;
      name = QInputDialog::getText(this, tr("Copy batch command"),
                                   tr("The batch tool reads named parameter sets. Save the current values as:"),
                                   QLineEdit::Normal, tr("set %1").arg(params_->setNames().size()), &ok)
                 .trimmed();
      if (!ok || name.isEmpty()) return {};
    }
    if (name != label && !params_->saveSet(name)) {
      showError(tr("Copy batch command"), tr("'%1' is a built-in set; choose another name.").arg(name));
      return {};
    }
    in.param_set = name.toStdString();
  }
  for (const std::string& p : params_->selectedPipelines()) in.specs.push_back(params_->spec(p));
  auto command = BatchCommand(in);
  if (!command.ok()) {
    showError(tr("Copy batch command"), QString::fromStdString(command.status().message()));
    return {};
  }
  const QString text = QString::fromStdString(*command);
  QGuiApplication::clipboard()->setText(text);
  logMessage(tr("batch command (copied): %1").arg(text));
  if (doc_->isModified()) {
    logMessage(tr("the map, mask or GT points have unsaved edits: the batch tool reads the saved files; save first"));
  }
  return text;
}

void StudioWindow::closeEvent(QCloseEvent* event) {
  if (!confirmDiscard()) {
    event->ignore();
    return;
  }
  runner_->cancel();
  recovery_->clear();
  event->accept();
}

}  // namespace locstudio
