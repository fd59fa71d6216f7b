#include "widgets/studio/run_manager.h"

#include <QMetaObject>
#include <QPointer>
#include <QThreadPool>
#include <QTimer>

#include <algorithm>
#include <chrono>

#include "widgets/studio/seed_group.h"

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

// The job a request is: its pipeline's (a newer request replaces it), or
// for a seed of a run over seeds one of its own.
std::string JobKey(const RunRequest& r) {
  if (r.seed_group == 0) return r.spec.name;
  return r.spec.name + " seed " + std::to_string(r.spec.seed) + " (over seeds " + std::to_string(r.seed_group) + ")";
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
    const std::string key = JobKey(r);
    pending_[key] = std::move(r);
  }
  debounce_->start();
  changed();
}

void RunManager::startNow(std::vector<RunRequest> requests) {
  for (RunRequest& r : requests) {
    const std::string key = JobKey(r);
    pending_[key] = std::move(r);
  }
  debounce_->stop();
  launchPending();
}

int RunManager::runSeeds(std::vector<RunRequest> requests) {
  if (requests.empty()) return 0;
  const int group = next_group_++;
  groups_[group].expected = requests.size();
  for (RunRequest& r : requests) r.seed_group = group;
  startNow(std::move(requests));
  return group;
}

void RunManager::seedDone(int group, std::shared_ptr<RunRecord> record, const QString& error) {
  const auto it = groups_.find(group);
  if (it == groups_.end()) return;
  SeedGroup& g = it->second;
  if (error.isEmpty()) {
    g.done.push_back(std::move(record));
  } else {
    g.errors.push_back("seed " + std::to_string(record->seed) + ": " + error.toStdString());
  }
  if (g.done.size() + g.errors.size() < g.expected) return;
  SeedGroup finished = std::move(g);
  groups_.erase(it);
  if (finished.done.empty()) return;  // every seed failed: their rows say why
  std::sort(finished.done.begin(), finished.done.end(), [](const auto& a, const auto& b) { return a->seed < b->seed; });
  auto summary = std::make_shared<RunRecord>(MakeSeedGroup(std::move(finished.done), std::move(finished.errors)));
  summary->id = next_id_++;
  ++finished_count_;
  emit runFinished(std::move(summary));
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
  groups_.clear();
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
  const std::string pipeline = JobKey(request);
  Job& job = running_[pipeline];
  job.id = next_id_++;
  job.cancel = CancelToken();
  job.fraction = 0.0;
  job.group = request.seed_group;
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
  const int group = it->second.group;
  running_.erase(it);
  if (group > 0) {
    if (!error.isEmpty()) emit runFailed(record);  // a failed seed is a row; the group reports the others
    seedDone(group, std::move(record), error);
  } else if (error.isEmpty()) {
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
