#pragma once
// StudioWindow: the locstudio main window — layout and wiring only. The map
// view is central; docks hold layers/tools, timeline, parameters, GT
// points, runs, plots, camera image and the message log. Projects open on a
// worker thread; runs go through the RunManager; map edits through the
// MapDocument's undo stack; edits are autosaved to a recovery folder.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <QByteArray>
#include <QMainWindow>

#include "engine/core/progress.h"
#include "engine/core/status.h"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QTableView;
class QTimer;

namespace locstudio {
class LocalizerRegistry;
}  // namespace locstudio

namespace locstudio {

class AnalysisLayerCache;
class CameraPanel;
class KeyframeBrowser;
class EmptyStateHint;
class GtPointsModel;
class GtPointsPanel;
class LayersPanel;
class MapDocument;
class MapView;
class ParameterPanel;
class PlotsPanel;
class RecoveryStore;
class RelocExplainer;
class StudyView;
struct PointSummary;
struct RunResult;
class RunManager;
class RunsModel;
class RunsView;
class TimelineWidget;
struct OccupancyGridCache;
struct RunRecord;
struct RecoveredEdits;
struct SavePlan;
struct Workspace;

class StudioWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit StudioWindow(const QString& recovery_dir = {}, QWidget* parent = nullptr);
  ~StudioWindow() override;

  // Opens on a worker; projectOpened() reports. Unsaved edits stay until the
  // new project has loaded (a failed open keeps the current one).
  void openProject(const QString& path);
  void openLogAndMap(const QString& log_path, const QString& map_path);
  bool isLoading() const { return loading_; }
  bool hasProject() const { return ws_ != nullptr; }
  // Save (workspace.h, SavePlan): the edited map, mask and GT points go to
  // new files beside the project and the parameter panel's unsaved values
  // into its pipelines; project.yaml changes (in place, only those keys)
  // when `change` says so, or, with kAsk, when the user agrees in a dialog
  // listing the files written and the keys changed. Cancelled when the
  // dialog is cancelled. A workspace without a project file writes the map
  // (and gt_points.csv beside it) as before.
  enum class ProjectFileChange { kAsk, kUpdate, kKeep };
  Status saveProject(const QString& map_yaml_path = {}, ProjectFileChange change = ProjectFileChange::kAsk);
  // Writes the parameter panel's named sets to param_sets.yaml beside the
  // project (atomically); done whenever a set is saved.
  Status saveParameterSets();
  // Saves the panel's values as the named set `name` (asked for when
  // empty); false when not saved (cancelled, or a built-in name).
  bool saveParametersAsSet(const QString& name = {});
  // Writes the amcl pipeline `pipeline` (the first amcl one when empty)
  // with the panel's values as a nav2 amcl params file.
  Status exportNav2Params(const QString& path, const QString& pipeline = {});
  // Map, mask, GT-point or parameter edits not saved (the title's '*').
  bool hasUnsavedEdits() const;
  // Re-runs the pipelines ticked in the parameter panel whose inputs
  // (parameters, seed, initial pose, map or mask) changed since their last
  // run, debounced or now; `all`: every ticked pipeline (Run > Re-run, F5).
  void rerun(bool debounce, bool all = false);
  // The locstudio-batch command that reproduces the current runs (a
  // project's pipelines with the panel's parameter set, on the saved map and
  // mask), also put on the clipboard and into the log. When the panel's
  // values are no saved set, they are saved as `save_as` first (asked for
  // when empty). Empty when there is nothing to reproduce.
  QString copyBatchCommand(const QString& save_as = {});
  // Runs each ticked pipeline's current parameters over `seeds` seeds (its
  // seed and the next ones), as one row of mean ± std (Run > Run over N seeds…).
  void runOverSeeds(int seeds);
  // Writes the batch tool's HTML report of the runs shown (displayedRuns:
  // their results as they stand, the map as edited, the current GT points)
  // into `out_dir` (asked for when empty) on a worker; reportExported()
  // says when it is written. False when nothing was started.
  bool exportReport(const QString& out_dir = {});
  bool isExportingReport() const { return report_thread_.joinable(); }
  void autosaveNow();
  // When the recovery folder holds edits: asks (or, with ask = false, just
  // accepts), reopens their project and re-applies them as one undoable edit.
  bool offerRecovery(bool ask = true);
  QString lastError() const { return last_error_; }
  QString lastLogLine() const { return last_log_line_; }
  static QString defaultProjectPath();

  Workspace* workspace() const { return ws_.get(); }
  MapView* mapView() const { return map_; }
  MapDocument* document() const { return doc_; }
  GtPointsModel* gtModel() const { return gt_model_; }
  GtPointsPanel* gtPanel() const { return gt_panel_; }
  ParameterPanel* parameterPanel() const { return params_; }
  RunsModel* runsModel() const { return runs_model_; }
  RunsView* runsView() const { return runs_view_; }
  // The runs the map view and the plots draw: the selected ones (or, with
  // none selected, the latest of each pipeline), the latest of each
  // pipeline that finished after the selection was made, and the baseline.
  std::vector<const RunRecord*> displayedRuns() const;
  RunManager* runManager() const { return runner_; }
  TimelineWidget* timeline() const { return timeline_; }
  PlotsPanel* plots() const { return plots_; }
  CameraPanel* cameraPanel() const { return camera_; }
  KeyframeBrowser* keyframeBrowser() const { return keyframes_; }
  // The relocalization explainer (studio_window_reloc.cpp): null until an
  // attempt was opened. showRelocAttempt opens it on attempt `index` of the
  // run the timeline's relocalization lane shows (the first shown run with
  // attempts) and moves the cursor there; false when there is no such attempt.
  RelocExplainer* relocExplainer() const { return reloc_explainer_; }
  bool showRelocAttempt(int index);
  // A study folder (locstudio-batch study) in the study view
  // (studio_window_study.cpp); the error, or empty when it opened. A point
  // chosen there is applied: applyStudyPoint.
  QString openStudy(const QString& dir);
  StudyView* studyView() const { return study_view_; }
  // Loads a study point's values into the parameter panel (its pipeline
  // selected alone) and re-runs that pipeline; false when the open project
  // has no such pipeline or a value does not apply.
  bool applyStudyPoint(const PointSummary& point);
  QDockWidget* dock(const QString& name) const;
  // View > Reset layout: every dock back where buildDocks put it, at the
  // default proportions (studio_window_layout.cpp).
  void resetLayout();
  // The hint over the map view while no project is open (open, new, the
  // recent projects); hidden once one opens.
  QWidget* emptyStateHint() const;

 signals:
  void projectOpened(bool ok, const QString& message);
  // An export finished: ok with the path of index.html, or the error.
  void reportExported(bool ok, const QString& message);

 protected:
  void closeEvent(QCloseEvent* event) override;
  // The bottom docks keep their share of the height across window resizes
  // (a separator drag sets a new share).
  void resizeEvent(QResizeEvent* event) override;
  bool event(QEvent* event) override;

 private:
  // The plots' share of the window's height by default: 240 px at 800, and
  // still room for the whole Layers panel above the camera.
  static constexpr double kDefaultBottomShare = 0.3;
  void buildDocks();
  void buildMenus();
  void wireMapView();
  void wireEdits();
  void wireRuns();
  void buildHelpMenu();  // studio_window_help.cpp
  void buildEmptyState();
  void applyDockProportions();
  void applyBottomShare();
  QDockWidget* bottomReference() const;
  void newProject();
  void finishOpen(const QString& path, const std::shared_ptr<Workspace>& result, const QString& error,
                  const QString& title);
  void adoptWorkspace(std::unique_ptr<Workspace> ws, const QString& path);
  void applyRecovery(const RecoveredEdits& edits);
  void showError(const QString& title, const QString& message);
  void logMessage(const QString& text);
  bool confirmDiscard();
  void updateModified();
  // The project-change dialog: kUpdate, kKeep, or kAsk for Cancel.
  ProjectFileChange askProjectChange(const SavePlan& plan);
  void addRecent(const QString& path);
  // The tick boxes per project (QSettings): which pipelines re-run.
  void restoreTicks(const QString& project_path);
  void saveTicks();
  void refreshRecentMenu();
  void onRunFinished(std::shared_ptr<RunRecord> record);
  void onGtPointsChanged();
  void refreshViews();
  void showRunHealth(const std::vector<const RunRecord*>& runs);
  void showRelocRun(const std::vector<const RunRecord*>& runs);  // studio_window_reloc.cpp
  void refreshScene();
  void stopReport();  // cancels a report being written and waits for it

  std::shared_ptr<const LocalizerRegistry> registry_;  // one for every session the window opens
  std::unique_ptr<Workspace> ws_;
  QString project_path_;
  std::unique_ptr<OccupancyGridCache> cache_;
  std::unique_ptr<AnalysisLayerCache> analysis_;  // the heat map and map-change layers
  std::unique_ptr<RecoveryStore> recovery_;
  std::unique_ptr<RecoveredEdits> pending_recovery_;
  MapDocument* doc_;
  MapView* map_;
  LayersPanel* layers_;
  TimelineWidget* timeline_;
  ParameterPanel* params_;
  GtPointsModel* gt_model_;
  GtPointsPanel* gt_panel_;
  RunsModel* runs_model_;
  RunsView* runs_view_;
  int selection_mark_ = 0;  // the newest run id when the user last changed the selection
  PlotsPanel* plots_;
  CameraPanel* camera_;
  KeyframeBrowser* keyframes_;
  RelocExplainer* reloc_explainer_ = nullptr;
  StudyView* study_view_ = nullptr;
  std::shared_ptr<const RunResult> reloc_run_;  // the relocalization lane's run
  QString reloc_run_name_;
  std::uint64_t run_map_version_ = 0;            // the map version the last runs used
  std::map<std::string, std::string> run_keys_;  // per pipeline: the inputs of its latest run
  QPlainTextEdit* log_;
  RunManager* runner_;
  QProgressBar* progress_;
  QLabel* hover_;
  QMenu* recent_menu_ = nullptr;
  EmptyStateHint* empty_state_ = nullptr;
  QByteArray default_layout_;                  // saveState() right after buildDocks
  double bottom_share_ = kDefaultBottomShare;  // the Plots dock's height / the window's
  std::vector<QAction*> save_actions_;         // Save, Save As: enabled while a project is open
  QTimer* autosave_;
  bool loading_ = false;
  bool autosave_dirty_ = false;
  QString last_error_;
  QString last_log_line_;
  std::thread report_thread_;  // File > Export report… (studio_window_report.cpp)
  CancelToken report_cancel_;
};

}  // namespace locstudio
