#include "widgets/studio/run_manager.h"

#include <QMetaObject>
#include <QPointer>
#include <QThreadPool>
#include <QTimer>

#include <chrono>
#include <numeric>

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
  cancel_.Cancel();
  pool_->waitForDone();
}

void RunManager::setDebounceMs(int ms) { debounce_->setInterval(ms); }

void RunManager::schedule(std::vector<RunRequest> requests) {
  pending_requests_ = std::move(requests);
  pending_ = true;
  cancel_.Cancel();  // a stale batch stops at its next scan and never reports
  ++generation_;
  running_ = 0;
  debounce_->start();
}

void RunManager::startNow(std::vector<RunRequest> requests) {
  debounce_->stop();
  pending_requests_ = std::move(requests);
  pending_ = true;
  launchPending();
}

void RunManager::cancel() {
  debounce_->stop();
  pending_ = false;
  pending_requests_.clear();
  cancel_.Cancel();
  ++generation_;  // results of the cancelled batch are dropped
  running_ = 0;
}

void RunManager::launchPending() {
  if (!pending_) return;
  pending_ = false;
  cancel_.Cancel();
  cancel_ = CancelToken();
  const int generation = ++generation_;
  std::vector<RunRequest> requests = std::move(pending_requests_);
  pending_requests_.clear();
  running_ = static_cast<int>(requests.size());
  fractions_.assign(requests.size(), 0.0);
  emit batchStarted(running_);
  QPointer<RunManager> self(this);
  for (std::size_t slot = 0; slot < requests.size(); ++slot) {
    const int id = next_id_++;
    const int s = static_cast<int>(slot);
    pool_->start([self, request = std::move(requests[slot]), cancel = cancel_, generation, s, id]() {
      LowerThisThreadPriority();
      auto last = std::chrono::steady_clock::now();
      auto progress = [&](double f, std::string_view) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::milliseconds(100)) return;
        last = now;
        QMetaObject::invokeMethod(self, [self, generation, s, f] {
          if (self) self->onWorkerProgress(generation, s, f);
        }, Qt::QueuedConnection);
      };
      auto run = ExecuteRun(request, progress, cancel);
      std::shared_ptr<RunRecord> record;
      QString error;
      if (run.ok()) {
        record = std::make_shared<RunRecord>(std::move(*run));
        record->id = id;
      } else {
        error = QString::fromStdString(run.status().message());
      }
      QMetaObject::invokeMethod(self, [self, generation, s, record, error] {
        if (self) self->onWorkerDone(generation, s, record, error);
      }, Qt::QueuedConnection);
    });
  }
}

void RunManager::onWorkerProgress(int generation, int slot, double fraction) {
  if (generation != generation_ || slot >= static_cast<int>(fractions_.size())) return;
  fractions_[static_cast<std::size_t>(slot)] = fraction;
  const double mean = std::accumulate(fractions_.begin(), fractions_.end(), 0.0) / static_cast<double>(fractions_.size());
  emit progressChanged(mean, tr("running %n pipeline(s)", nullptr, running_));
}

void RunManager::onWorkerDone(int generation, int slot, std::shared_ptr<RunRecord> record, QString error) {
  if (generation != generation_) return;  // stale: a newer batch replaced it
  if (slot < static_cast<int>(fractions_.size())) fractions_[static_cast<std::size_t>(slot)] = 1.0;
  --running_;
  if (record) {
    ++finished_count_;
    emit runFinished(std::move(record));
  } else {
    emit runFailed(error);
  }
  if (running_ <= 0 && !pending_) {
    running_ = 0;
    emit batchFinished();
  }
}

}  // namespace locstudio
