// StudioWindow: opening, saving, recent projects and recovery.

#include <algorithm>

#include <QAction>
#include <QApplication>
#include <QCryptographicHash>
#include <QDir>
#include <QDateTime>
#include <QFileInfo>
#include <QInputDialog>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QThreadPool>
#include <QUndoStack>

#include "app/gui/empty_state_hint.h"
#include "app/gui/grid_cache.h"
#include "app/gui/new_project_dialog.h"
#include "app/gui/recovery_store.h"
#include "app/gui/studio_window.h"
#include "engine/io/gt_points_io.h"
#include "engine/project/project.h"
#include "widgets/studio/camera_panel.h"
#include "widgets/studio/keyframe_browser.h"
#include "widgets/studio/gt_points_model.h"
#include "widgets/studio/gt_points_panel.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/map_view.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

namespace {

std::string GtPointsPathBeside(const std::string& map_yaml) {
  return (QFileInfo(QString::fromStdString(map_yaml)).absolutePath() + "/gt_points.csv").toStdString();
}

}  // namespace

QString StudioWindow::defaultProjectPath() {
  QString root = qEnvironmentVariable("LOCSTUDIO_PROJECTS_DIR");
  if (root.isEmpty()) root = QCoreApplication::applicationDirPath() + "/../../projects";
#ifdef LOCSTUDIO_SOURCE_DIR
  if (!QFileInfo::exists(root)) root = QStringLiteral(LOCSTUDIO_SOURCE_DIR "/projects");
#endif
  const QString dir = QDir::cleanPath(root + "/dynamic-corridor");
  return QFileInfo::exists(dir + "/project.yaml") ? dir + "/project.yaml" : dir;
}

bool StudioWindow::hasUnsavedEdits() const {
  return ws_ != nullptr &&
         (doc_->isModified() || params_->isModified());  // map, mask and GT points share the undo stack
}

void StudioWindow::updateModified() { setWindowModified(hasUnsavedEdits()); }

bool StudioWindow::confirmDiscard() {
  if (!hasUnsavedEdits()) return true;
  QStringList what;
  if (doc_->isModified()) what << tr("the map or the ground-truth points");
  if (params_->isModified()) what << tr("the parameters");
  const auto answer = QMessageBox::question(this, tr("Unsaved edits"),
                                            tr("%1 have unsaved edits. Save them first?").arg(what.join(tr(" and "))),
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) {
    if (Status s = saveProject(); !s.ok()) {
      if (s.code() != StatusCode::kCancelled) showError(tr("Save"), QString::fromStdString(s.message()));
      return false;
    }
    // project.yaml kept as it was: the parameters can still go to a named set.
    if (params_->isModified() && !saveParametersAsSet()) return false;
  }
  return true;
}

void StudioWindow::openProject(const QString& path) {
  if (loading_ || !confirmDiscard()) return;
  loading_ = true;
  progress_->setRange(0, 0);
  progress_->setFormat(tr("opening %1").arg(path));
  progress_->show();
  logMessage(tr("opening %1").arg(path));
  QPointer<StudioWindow> self(this);
  QThreadPool::globalInstance()->start([self, path, registry = registry_] {
    auto ws = OpenWorkspace(path.toStdString(), registry);
    std::shared_ptr<Workspace> result;
    QString error;
    if (ws.ok()) {
      result = std::make_shared<Workspace>(std::move(*ws));
      std::vector<std::string> warnings;
      const std::string gt = GtPointsPathBeside(result->map_path);
      if (!result->project && QFileInfo::exists(QString::fromStdString(gt))) {
        auto pts = ReadGtPointsCsv(gt);
        if (pts.ok())
          result->gt_points = std::move(*pts);
        else
          warnings.push_back(pts.status().message());
      }
      LoadStudioFiles(result.get(), &warnings);
      for (const auto& w : warnings) error += (error.isEmpty() ? "" : "\n") + QString::fromStdString(w);
    } else {
      error = QString::fromStdString(ws.status().message());
    }
    QMetaObject::invokeMethod(
        qApp,
        [self, path, result, error] {
          if (StudioWindow* w = self.data()) w->finishOpen(path, result, error, tr("Open project"));
        },
        Qt::QueuedConnection);
  });
}

void StudioWindow::openLogAndMap(const QString& log_path, const QString& map_path) {
  if (loading_ || !confirmDiscard()) return;
  loading_ = true;
  progress_->setRange(0, 0);
  progress_->show();
  QPointer<StudioWindow> self(this);
  QThreadPool::globalInstance()->start([self, log_path, map_path, registry = registry_] {
    auto ws = OpenLogAndMap(log_path.toStdString(), map_path.toStdString(), registry);
    std::shared_ptr<Workspace> result = ws.ok() ? std::make_shared<Workspace>(std::move(*ws)) : nullptr;
    QString error = ws.ok() ? QString() : QString::fromStdString(ws.status().message());
    if (result) {
      std::vector<std::string> warnings;
      LoadStudioFiles(result.get(), &warnings);
      for (const auto& w : warnings) error += (error.isEmpty() ? "" : "\n") + QString::fromStdString(w);
    }
    QMetaObject::invokeMethod(
        qApp,
        [self, log_path, result, error] {
          if (StudioWindow* w = self.data()) w->finishOpen(log_path, result, error, tr("New project"));
        },
        Qt::QueuedConnection);
  });
}

void StudioWindow::finishOpen(const QString& path, const std::shared_ptr<Workspace>& result, const QString& error,
                              const QString& title) {
  loading_ = false;
  progress_->setRange(0, 1000);
  progress_->hide();
  if (!result) {
    showError(title, tr("Could not open %1:\n%2").arg(path, error));
    emit projectOpened(false, error);
    return;
  }
  if (!error.isEmpty()) showError(title, error);  // a side file (GT points, mask, parameter sets) was not loaded
  adoptWorkspace(std::make_unique<Workspace>(std::move(*result)), path);
}

void StudioWindow::newProject() {
  NewProjectDialog dialog(this);
  if (dialog.exec() == QDialog::Accepted) openLogAndMap(dialog.logPath(), dialog.mapPath());
}

void StudioWindow::adoptWorkspace(std::unique_ptr<Workspace> ws, const QString& path) {
  runner_->cancel();
  run_keys_.clear();
  camera_->setLog(nullptr);  // before the old log goes
  keyframes_->setLibrary(nullptr);
  keyframes_->setLog(nullptr, {});
  runs_model_->clear();
  ws_ = std::move(ws);
  project_path_ = path;
  *cache_ = OccupancyGridCache();
  doc_->reset(&ws_->map, &ws_->mask, ws_->map_path, ws_->map_metadata);
  gt_model_->reset(&ws_->gt_points, ws_->StartStamp());
  gt_panel_->setGroundTruth(std::shared_ptr<const Trajectory>(ws_->session, &ws_->session->ground_truth()));
  // The parameter panel starts from the project's pipelines: their names,
  // parameters, seeds and initial poses.
  const QString problems = params_->setPipelines(ws_->session->shared_registry(), ws_->pipelines());
  restoreTicks(path);
  if (!problems.isEmpty()) logMessage(tr("project parameters: %1").arg(problems));
  params_->importSets(ws_->parameter_sets);
  autosave_dirty_ = false;
  camera_->setLog(ws_->log.get());
  keyframes_->setLog(ws_->log, ws_->ground_truth());
  keyframes_->setLibrary(ws_->hybrid_map);
  if (ws_->hybrid_map) {
    logMessage(tr("hybrid map: %1 keyframes, %2 OctoMap voxels")
                   .arg(ws_->hybrid_map->keyframes.size())
                   .arg(ws_->octomap_voxels.size()));
  }
  if (!ws_->octomap_problem.empty())
    logMessage(tr("OctoMap not shown: %1").arg(QString::fromStdString(ws_->octomap_problem)));
  timeline_->setRange(ws_->StartStamp(), ws_->EndStamp());
  timeline_->setCursor(ws_->StartStamp());
  camera_->setCursor(ws_->StartStamp());
  setWindowTitle(QString("locstudio — %1 [*]").arg(QString::fromStdString(ws_->name)));
  setWindowModified(false);
  for (QAction* a : save_actions_) a->setEnabled(true);
  addRecent(path);
  logMessage(tr("opened %1: %2 events (%3 camera frames), %4 x %5 cells at %6 m")
                 .arg(path)
                 .arg(ws_->log->size())
                 .arg(ws_->log->Count(SensorKind::kRgbd))
                 .arg(ws_->map.width())
                 .arg(ws_->map.height())
                 .arg(ws_->map.resolution()));
  if (pending_recovery_ && pending_recovery_->project_path == path) applyRecovery(*pending_recovery_);
  pending_recovery_.reset();
  map_->fitView();
  refreshViews();
  rerun(false, true);
  emit projectOpened(true, path);
}

StudioWindow::ProjectFileChange StudioWindow::askProjectChange(const SavePlan& plan) {
  const QDir dir(QString::fromStdString(StudioDir(*ws_)));
  const QString project = QFileInfo(QString::fromStdString(ws_->project_file)).fileName();
  QStringList files, keys;
  for (const std::string& f : plan.written) {
    const bool replaced = std::find(plan.replaced.begin(), plan.replaced.end(), f) != plan.replaced.end();
    files << "  " + dir.relativeFilePath(QString::fromStdString(f)) + (replaced ? tr(" (replaced)") : tr(" (new)"));
  }
  for (const ProjectKeyChange& c : plan.changes) keys << "  " + QString::fromStdString(DescribeChange(c));
  QMessageBox box(QMessageBox::Question, tr("Save"), {}, QMessageBox::Cancel, this);
  box.setObjectName("project_change");
  box.setText(files.isEmpty()
                  ? tr("Update %1 with the parameters?").arg(project)
                  : tr("Save writes the edits to:\n%1\n\nUpdate %2 to use them?").arg(files.join('\n'), project));
  box.setInformativeText(tr("Only these keys of %1 change; its comments and other lines stay as they are:\n%2\n\n"
                            "Keep %1: the edits go to new files only and %1 stays byte for byte.")
                             .arg(project, keys.join('\n')));
  QPushButton* update = box.addButton(tr("Update %1").arg(project), QMessageBox::AcceptRole);
  update->setObjectName("update_project");
  QPushButton* keep = box.addButton(tr("Keep %1").arg(project), QMessageBox::RejectRole);
  keep->setObjectName("keep_project");
  box.setDefaultButton(update);
  box.setEscapeButton(box.button(QMessageBox::Cancel));
  box.exec();
  if (box.clickedButton() == update) return ProjectFileChange::kUpdate;
  if (box.clickedButton() == keep) return ProjectFileChange::kKeep;
  return ProjectFileChange::kAsk;
}

Status StudioWindow::saveProject(const QString& map_yaml_path, ProjectFileChange change) {
  if (!ws_) return InvalidArgument("no project is open");
  if (!ws_->project) {
    const std::string target = map_yaml_path.isEmpty() ? doc_->path() : map_yaml_path.toStdString();
    const std::string gt = GtPointsPathBeside(target.empty() ? ws_->map_path : target);
    const bool write_gt = !ws_->gt_points.empty() || QFileInfo::exists(QString::fromStdString(gt));
    LS_RETURN_IF_ERROR(doc_->save(target));
    LS_RETURN_IF_ERROR(SaveMask(*ws_));
    ws_->map_path = doc_->path();
    if (write_gt) LS_RETURN_IF_ERROR(WriteGtPointsCsv(GtPointsPathBeside(ws_->map_path), ws_->gt_points));
  } else {
    // The panel's values when they are not the project's: unsaved edits, or
    // a named set loaded (the dialog lists what would change).
    std::vector<PipelineSpec> specs;
    if (params_->isModified() || params_->currentSetName() != "project") {
      for (const std::string& name : params_->pipelines()) specs.push_back(params_->spec(name));
    }
    LS_ASSIGN_OR_RETURN(SavePlan plan, PlanSave(*ws_, true, specs, map_yaml_path.toStdString()));
    if (plan.empty()) {
      logMessage(tr("nothing to save: the map, mask, GT points and parameters are as saved"));
      doc_->markSaved(ws_->map_path);
      updateModified();
      return Status::Ok();
    }
    if (change == ProjectFileChange::kAsk)
      change = plan.changes.empty() ? ProjectFileChange::kUpdate : askProjectChange(plan);
    if (change == ProjectFileChange::kAsk) return Cancelled("save cancelled");
    if (change == ProjectFileChange::kKeep) {
      LS_ASSIGN_OR_RETURN(plan, PlanSave(*ws_, false, {}, map_yaml_path.toStdString()));
    }
    LS_RETURN_IF_ERROR(SaveProject(*ws_, plan));
    if (plan.update_project && !specs.empty()) params_->markProjectSaved();
    QStringList files;
    for (const std::string& f : plan.written) files << QString::fromStdString(f);
    logMessage(plan.update_project
                   ? tr("saved %1 and %2").arg(files.join(", "), QString::fromStdString(ws_->project_file))
                   : tr("saved %1; %2 unchanged").arg(files.join(", "), QString::fromStdString(ws_->project_file)));
  }
  doc_->markSaved(ws_->map_path);
  autosave_dirty_ = false;
  recovery_->clear();
  updateModified();
  return Status::Ok();
}

Status StudioWindow::saveParameterSets() {
  if (!ws_) return InvalidArgument("no project is open");
  ws_->parameter_sets = params_->exportSets();
  return WriteParameterSets(ParameterSetsPath(*ws_), ws_->parameter_sets);
}

bool StudioWindow::saveParametersAsSet(const QString& name) {
  if (!ws_) return false;
  QString set = name;
  if (set.isEmpty()) {
    bool ok = false;
    set = QInputDialog::getText(this, tr("Save parameter set"), tr("Save the parameters as the set:"),
                                QLineEdit::Normal, tr("set %1").arg(params_->setNames().size()), &ok)
              .trimmed();
    if (!ok || set.isEmpty()) return false;
  }
  if (!params_->saveSet(set)) {  // setsChanged writes param_sets.yaml
    showError(tr("Save parameter set"), tr("'%1' is a built-in set; choose another name.").arg(set));
    return false;
  }
  updateModified();
  return true;
}

Status StudioWindow::exportNav2Params(const QString& path, const QString& pipeline) {
  if (!ws_) return InvalidArgument("no project is open");
  std::string name = pipeline.toStdString();
  for (const std::string& p : params_->pipelines()) {
    if (name.empty() && params_->spec(p).pipeline == "amcl") name = p;
  }
  if (name.empty()) return InvalidArgument("the project has no amcl pipeline");
  LS_RETURN_IF_ERROR(ExportNav2Params(*ws_, params_->spec(name), path.toStdString()));
  logMessage(tr("%1's parameters (%2) exported as nav2 params to %3")
                 .arg(QString::fromStdString(name), params_->currentSetLabel(), path));
  return Status::Ok();
}

void StudioWindow::autosaveNow() {
  if (!ws_) return;
  if (!doc_->isModified()) {
    if (recovery_->exists()) recovery_->clear();
    return;
  }
  if (!autosave_dirty_) return;
  if (Status s = recovery_->save(project_path_, ws_->map, ws_->mask, ws_->gt_points); !s.ok()) {
    logMessage(tr("autosave failed: %1").arg(QString::fromStdString(s.message())));
    return;
  }
  autosave_dirty_ = false;
}

bool StudioWindow::offerRecovery(bool ask) {
  if (!recovery_->exists()) return false;
  auto edits = recovery_->load();
  if (!edits.ok()) {
    logMessage(tr("recovery file unreadable, discarded: %1").arg(QString::fromStdString(edits.status().message())));
    recovery_->clear();
    return false;
  }
  if (ask) {
    const auto answer =
        QMessageBox::question(this, tr("Recover unsaved edits"),
                              tr("locstudio did not close normally. Recover the unsaved edits of %1 (autosaved %2)?")
                                  .arg(edits->project_path, edits->saved_at.toString()),
                              QMessageBox::Yes | QMessageBox::No);
    if (answer != QMessageBox::Yes) {
      recovery_->clear();
      return false;
    }
  }
  pending_recovery_ = std::make_unique<RecoveredEdits>(std::move(*edits));
  if (ws_ && project_path_ == pending_recovery_->project_path) {
    applyRecovery(*pending_recovery_);
    pending_recovery_.reset();
  } else {
    openProject(pending_recovery_->project_path);
  }
  return true;
}

void StudioWindow::applyRecovery(const RecoveredEdits& edits) {
  const OccupancyGrid* map = doc_->map();
  if (map == nullptr || map->width() != edits.map.width() || map->height() != edits.map.height()) {
    showError(tr("Recovery"), tr("The recovered map does not match the project's map size; not applied."));
    return;
  }
  doc_->undoStack()->beginMacro(tr("Recovered edits"));  // one undoable edit: map, mask and points
  doc_->replaceAll(MapLayer::kMap, edits.map, tr("Recovered map"));
  if (edits.has_mask) doc_->replaceAll(MapLayer::kMask, edits.mask, tr("Recovered mask"));
  gt_model_->replaceAll(edits.gt_points, tr("Recovered GT points"));
  doc_->undoStack()->endMacro();
  logMessage(tr("recovered the edits autosaved %1").arg(edits.saved_at.toString()));
}

namespace {

QString TicksKey(const QString& project_path) {
  return "ticks/" +
         QString::fromLatin1(QCryptographicHash::hash(project_path.toUtf8(), QCryptographicHash::Sha1).toHex());
}

}  // namespace

void StudioWindow::restoreTicks(const QString& project_path) {
  const QVariant saved = QSettings().value(TicksKey(project_path));
  if (!saved.isValid()) return;  // first open: every pipeline of the project
  std::vector<std::string> names;
  for (const QString& n : saved.toStringList()) names.push_back(n.toStdString());
  params_->setSelectedPipelines(names);
}

void StudioWindow::saveTicks() {
  if (!ws_ || project_path_.isEmpty()) return;
  QStringList names;
  for (const std::string& n : params_->selectedPipelines()) names << QString::fromStdString(n);
  QSettings().setValue(TicksKey(project_path_), names);
}

void StudioWindow::addRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recentProjects").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > 8) recent.removeLast();
  settings.setValue("recentProjects", recent);
  refreshRecentMenu();
}

void StudioWindow::refreshRecentMenu() {
  if (!recent_menu_) return;
  recent_menu_->clear();
  const QStringList recent = QSettings().value("recentProjects").toStringList();
  for (const QString& p : recent) recent_menu_->addAction(p, this, [this, p] { openProject(p); });
  recent_menu_->setEnabled(!recent.isEmpty());
  if (empty_state_) empty_state_->setRecent(recent);
}

}  // namespace locstudio
