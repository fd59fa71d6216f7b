// File > Export report…: the batch tool's HTML report of the runs the
// studio shows (report_export.h), written on a worker thread. The plots are
// Qt Charts drawings, which must be made on the GUI thread: the worker
// posts each one there and waits (checking for cancel), so the event loop
// keeps running between plots.

#include <chrono>
#include <filesystem>
#include <future>

#include <QApplication>
#include <QFileDialog>
#include <QStatusBar>
#include <QThread>

#include "app/gui/grid_cache.h"
#include "app/gui/studio_window.h"
#include "engine/project/session.h"
#include "widgets/plots/qt_plot_renderer.h"
#include "widgets/studio/map_document.h"
#include "widgets/studio/report_export.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

namespace {

// A PlotRenderer callable from any thread: each drawing is made by a
// QtPlotRenderer on the GUI thread.
class GuiThreadPlotRenderer final : public plots::PlotRenderer {
 public:
  GuiThreadPlotRenderer(std::shared_ptr<plots::QtPlotRenderer> renderer, CancelToken cancel)
      : renderer_(std::move(renderer)), cancel_(std::move(cancel)) {}

  Expected<std::string> RenderPng(const plots::PlotSpec& spec, int width_px, int height_px) const override {
    return OnGuiThread([=](const plots::QtPlotRenderer& r) { return r.RenderPng(spec, width_px, height_px); });
  }
  Expected<std::string> RenderSvg(const plots::PlotSpec& spec, int width_px, int height_px) const override {
    return OnGuiThread([=](const plots::QtPlotRenderer& r) { return r.RenderSvg(spec, width_px, height_px); });
  }

 private:
  template <typename F>
  Expected<std::string> OnGuiThread(F draw) const {
    if (QThread::currentThread() == qApp->thread()) return draw(*renderer_);
    auto promise = std::make_shared<std::promise<Expected<std::string>>>();
    std::future<Expected<std::string>> done = promise->get_future();
    // The task owns what it uses: it may run after the export was abandoned.
    QMetaObject::invokeMethod(
        qApp, [renderer = renderer_, promise, draw] { promise->set_value(draw(*renderer)); }, Qt::QueuedConnection);
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (cancel_.cancelled()) return Cancelled();
    }
    return done.get();
  }

  std::shared_ptr<plots::QtPlotRenderer> renderer_;
  CancelToken cancel_;
};

}  // namespace

bool StudioWindow::exportReport(const QString& out_dir) {
  if (!ws_ || loading_) return false;
  if (report_thread_.joinable()) {
    logMessage(tr("a report is being written already"));
    return false;
  }
  QString dir = out_dir;
  if (dir.isEmpty()) {
    const std::filesystem::path beside = ws_->project_file.empty()
                                             ? std::filesystem::path("report")
                                             : std::filesystem::path(ws_->project_file).parent_path() / "studio-report";
    dir = QFileDialog::getSaveFileName(this, tr("Export report to folder"), QString::fromStdString(beside.string()),
                                       tr("Report folder (*)"));
    if (dir.isEmpty()) return false;
  }
  ReportExport request;
  request.out_dir = dir.toStdString();
  for (const RunRecord* r : displayedRuns()) request.runs.push_back(r);
  request.map = std::make_shared<const OccupancyGrid>(ws_->map);
  request.run_map = cache_->Snapshot(ws_->map, ws_->mask, doc_->version());
  request.map_revision = doc_->revisionLabel();
  auto session = ReportSessionOf(*ws_, request);
  if (!session.ok()) {
    showError(tr("Export report"), QString::fromStdString(session.status().message()));
    return false;
  }
  auto renderer = plots::QtPlotRenderer::Create();
  if (!renderer.ok()) {
    showError(tr("Export report"), QString::fromStdString(renderer.status().message()));
    return false;
  }
  report_cancel_ = CancelToken();
  auto plots = std::make_shared<GuiThreadPlotRenderer>(std::shared_ptr<plots::QtPlotRenderer>(std::move(*renderer)),
                                                       report_cancel_);
  logMessage(
      tr("writing the report of %n run(s) to %1", nullptr, static_cast<int>((*session)->project().pipelines.size()))
          .arg(dir));
  std::shared_ptr<Session> report_session(std::move(*session));
  const std::string project_file = ws_->project_file;
  const CancelToken cancel = report_cancel_;
  report_thread_ = std::thread([this, report_session, plots, project_file, request, cancel] {
    ReportRequest report;
    report.out_dir = request.out_dir;
    const ProgressFn progress = [this](double f, std::string_view stage) {
      QMetaObject::invokeMethod(
          this,
          [this, f, stage = QString::fromUtf8(stage.data(), static_cast<int>(stage.size()))] {
            statusBar()->showMessage(tr("report: %1 (%2 %)").arg(stage).arg(static_cast<int>(f * 100)), 2000);
          },
          Qt::QueuedConnection);
    };
    auto summary = WriteSessionReport(*report_session, project_file, *plots, report, progress, cancel);
    const bool ok = summary.ok();
    const QString message =
        ok ? QString::fromStdString(summary->index_html) : QString::fromStdString(summary.status().message());
    QMetaObject::invokeMethod(
        this,
        [this, ok, message] {
          if (report_thread_.joinable()) report_thread_.join();
          if (ok) {
            logMessage(tr("report written: %1").arg(message));
          } else {
            showError(tr("Export report"), message);
          }
          emit reportExported(ok, message);
        },
        Qt::QueuedConnection);
  });
  return true;
}

void StudioWindow::stopReport() {
  if (!report_thread_.joinable()) return;
  report_cancel_.Cancel();
  report_thread_.join();
}

}  // namespace locstudio
