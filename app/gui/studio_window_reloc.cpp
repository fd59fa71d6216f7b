// The relocalization explainer of the studio: the timeline's lane follows
// the first shown run with relocalization attempts (a selected run comes
// first: select a run to see its attempts); a click on a marker opens the
// explainer dialog on that attempt (query image from the log, keyframes
// from the hybrid map, a crop of the edited map with the ground truth at
// the stamp), moves the cursor to its stamp and highlights the attempt's
// retrieved keyframes on the map view.

#include "app/gui/studio_window.h"

#include "engine/pipeline/runner.h"
#include "engine/report/reloc_explain.h"
#include "engine/sensors/sensor_stream.h"
#include "widgets/studio/reloc_explainer.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/timeline_widget.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

void StudioWindow::showRelocRun(const std::vector<const RunRecord*>& runs) {
  const RunRecord* reloc = nullptr;
  for (const RunRecord* r : runs) {
    if (reloc == nullptr && r->result && !r->result->relocalizations.empty()) reloc = r;
  }
  reloc_run_ = reloc != nullptr ? reloc->result : nullptr;
  reloc_run_name_ = reloc != nullptr
                        ? QStringLiteral("%1 #%2").arg(QString::fromStdString(reloc->pipeline)).arg(reloc->id)
                        : QString();
  timeline_->setRelocRun(reloc_run_.get(), reloc_run_name_);
}

bool StudioWindow::showRelocAttempt(int index) {
  if (!reloc_run_ || !ws_ || index < 0 || index >= static_cast<int>(reloc_run_->relocalizations.size())) return false;
  const RelocAttempt& attempt = reloc_run_->relocalizations[static_cast<std::size_t>(index)];
  std::optional<Image> query;
  const std::shared_ptr<const LogSource> source =
      ws_->log ? InMemoryLogSource(ws_->log) : (ws_->session ? ws_->session->log_source() : nullptr);
  if (source) {
    auto images = CameraImagesAt(*source, {attempt.stamp});
    if (images.ok() && !images->empty()) query = std::move(images->front());
  }
  if (reloc_explainer_ == nullptr) {
    reloc_explainer_ = new RelocExplainer(this);
    connect(reloc_explainer_, &QDialog::finished, this, [this] { refreshScene(); });
  }
  const HybridMap* map = ws_->session ? ws_->session->hybrid_map().get() : nullptr;
  std::optional<Pose2> truth;
  if (ws_->session) {
    const Trajectory& gt = ws_->ground_truth();
    if (!gt.empty() && attempt.stamp >= gt[0].stamp && attempt.stamp <= gt[gt.size() - 1].stamp) {
      if (const std::optional<Pose3> p = gt.At(attempt.stamp)) truth = p->ToPose2();
    }
  }
  reloc_explainer_->setAttempt(attempt, index, reloc_run_name_, ws_->StartStamp(), map, query, &ws_->map, truth);
  reloc_explainer_->show();
  reloc_explainer_->raise();
  timeline_->setCursor(attempt.stamp);
  refreshScene();  // the attempt's keyframes highlighted on the map
  return true;
}

}  // namespace locstudio
