#include "widgets/studio/run_manager.h"

#include <QMetaObject>
#include <QPointer>
#include <QThreadPool>
#include <QTimer>

#include <chrono>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace locstudio {

namespace {

// Workers yield to the GUI thread: a nicer scheduling priority for the
// calling thread (Linux nice values are per thread).
void LowerThisThreadPriority() {
#ifdef __linux__
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
#endif
}

}  // namespace

RunManager::RunManager(QObject* parent) : QObject(parent), pool_(new QThreadPool(this)), debounce_(new QTimer(this)) {
  pool_->setMaxThreadCount(std::max(1, QThread::idealThreadCount()));
  debounce_->setSingleShot(true);
  debounce_->setInterval(300);
  connect(debounce_, &QTimer::timeout, this, &RunManager::launchPending);
}

RunManager::~RunManager() {
  for (auto& [pipeline, job] : running_) job.cancel.Cancel();
  pool_->waitForDone();
}

void RunManager::setDebounceMs(int ms) { debounce_->setInterval(ms); }

std::vector<std::string> RunManager::activePipelines() const {
  std::vector<std::string> out;
  for (const auto& [pipeline, request] : pending_) out.push_back(pipeline);
  for (const auto& [pipeline, job] : running_) {
    if (pending_.count(pipeline) == 0) out.push_back(pipeline);
  }
  return out;
}

void RunManager::schedule(std::vector<RunRequest> requests) {
  for (RunRequest& r : requests) {
    const std::string name = r.spec.name;
    pending_[name] = std::move(r);
  }
  debounce_->start();
  changed();
}

void RunManager::startNow(std::vector<RunRequest> requests) {
  for (RunRequest& r : requests) {
    const std::string name = r.spec.name;
    pending_[name] = std::move(r);
  }
  debounce_->stop();
  launchPending();
}

void RunManager::cancel() {
  debounce_->stop();
  for (const auto& [pipeline, request] : pending_) {
    if (running_.count(pipeline) == 0)
      emit runCancelled(0, QString::fromStdString(pipeline), tr("cancelled before it started"));
  }
  pending_.clear();
  for (auto it = running_.begin(); it != running_.end();) {
    it->second.cancel.Cancel();
    emit runCancelled(it->second.id, QString::fromStdString(it->first), tr("cancelled"));
    it = running_.erase(it);  // its result, if any, is dropped
  }
  changed();
}

void RunManager::cancelRunning(const std::string& pipeline, const QString& why) {
  const auto it = running_.find(pipeline);
  if (it == running_.end()) return;
  it->second.cancel.Cancel();
  emit runCancelled(it->second.id, QString::fromStdString(pipeline), why);
  running_.erase(it);
}

void RunManager::launchPending() {
  std::map<std::string, RunRequest> requests;
  requests.swap(pending_);
  for (auto& [pipeline, request] : requests) {
    cancelRunning(pipeline, tr("superseded"));
    launch(std::move(request));
  }
  changed();
}

void RunManager::launch(RunRequest request) {
  const std::string pipeline = request.spec.name;
  Job& job = running_[pipeline];
  job.id = next_id_++;
  job.cancel = CancelToken();
  job.fraction = 0.0;
  emit runStarted(job.id, QString::fromStdString(pipeline));
  QPointer<RunManager> self(this);
  pool_->start([self, request = std::move(request), cancel = job.cancel, id = job.id, pipeline]() {
    LowerThisThreadPriority();
    auto last = std::chrono::steady_clock::now();
    auto progress = [&](double f, std::string_view) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(100)) return;
      last = now;
      QMetaObject::invokeMethod(
          self,
          [self, id, pipeline, f] {
            if (self) self->onWorkerProgress(id, pipeline, f);
          },
          Qt::QueuedConnection);
    };
    auto run = ExecuteRun(request, progress, cancel);
    std::shared_ptr<RunRecord> record;
    QString error;
    if (run.ok()) {
      record = std::make_shared<RunRecord>(std::move(*run));
    } else {
      error = QString::fromStdString(run.status().message());
      record = std::make_shared<RunRecord>(FailedRecord(request, run.status().message()));
    }
    record->id = id;
    QMetaObject::invokeMethod(
        self,
        [self, id, pipeline, record, error] {
          if (self) self->onWorkerDone(id, pipeline, record, error);
        },
        Qt::QueuedConnection);
  });
}

void RunManager::onWorkerProgress(int id, const std::string& pipeline, double fraction) {
  const auto it = running_.find(pipeline);
  if (it == running_.end() || it->second.id != id) return;  // cancelled or superseded
  it->second.fraction = fraction;
  emitProgress();
}

void RunManager::emitProgress() {
  if (running_.empty()) return;
  double sum = 0.0;
  for (const auto& [pipeline, job] : running_) sum += job.fraction;
  emit progressChanged(sum / static_cast<double>(running_.size()), activeCount());
}

void RunManager::onWorkerDone(int id, const std::string& pipeline, std::shared_ptr<RunRecord> record, QString error) {
  const auto it = running_.find(pipeline);
  if (it == running_.end() || it->second.id != id) return;  // stale: cancelled or superseded
  running_.erase(it);
  if (error.isEmpty()) {
    ++finished_count_;
    emit runFinished(std::move(record));
  } else {
    emit runFailed(std::move(record));
  }
  changed();
}

void RunManager::changed() {
  emit activeChanged(activeCount());
  emitProgress();
  if (activeCount() == 0) emit allFinished();
}

}  // namespace locstudio
