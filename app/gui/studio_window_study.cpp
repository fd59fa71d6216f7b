// The study view of the studio: File > Open study… reads a study folder
// (locstudio-batch study) into a StudyView; a point chosen there has its
// values loaded into the parameter panel and its pipeline re-run live.

#include "app/gui/studio_window.h"

#include <QFileDialog>

#include "engine/study/study_analysis.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/study_view.h"

namespace locstudio {

QString StudioWindow::openStudy(const QString& dir) {
  if (study_view_ == nullptr) {
    study_view_ = new StudyView(this);
    connect(study_view_, &StudyView::pointChosen, this, [this](const PointSummary& p) { (void)applyStudyPoint(p); });
  }
  const QString error = study_view_->open(dir, *registry_);
  if (!error.isEmpty()) {
    logMessage(tr("study: %1").arg(error));
    return error;
  }
  study_view_->show();
  study_view_->raise();
  return {};
}

bool StudioWindow::applyStudyPoint(const PointSummary& point) {
  const std::vector<std::string> names = params_->pipelines();
  if (std::find(names.begin(), names.end(), point.pipeline) == names.end()) {
    logMessage(tr("study point %1: the open project has no pipeline %2")
                   .arg(point.point)
                   .arg(QString::fromStdString(point.pipeline)));
    return false;
  }
  for (const auto& [key, value] : point.params) {
    const QString problem = params_->setValue(point.pipeline, key, value);
    if (!problem.isEmpty()) {
      logMessage(tr("study point %1: %2").arg(point.point).arg(problem));
      return false;
    }
  }
  params_->setSelectedPipelines({point.pipeline});
  logMessage(tr("study point %1 loaded into %2").arg(point.point).arg(QString::fromStdString(point.pipeline)));
  rerun(false, false);
  return true;
}

}  // namespace locstudio
