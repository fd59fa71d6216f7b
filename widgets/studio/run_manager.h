#pragma once
// RunManager: runs localization pipelines off the GUI thread. schedule()
// starts a batch after a debounce delay (a newer schedule replaces a pending
// one and cancels the running batch through its CancelToken, so a stale run
// never reports); progress and results arrive on the GUI thread.

#include <memory>
#include <vector>

#include <QObject>
#include <QString>

#include "widgets/studio/run_job.h"

class QThreadPool;
class QTimer;

namespace locstudio {

class RunManager : public QObject {
  Q_OBJECT

 public:
  explicit RunManager(QObject* parent = nullptr);
  ~RunManager() override;  // cancels and waits for the workers

  void setDebounceMs(int ms);
  void schedule(std::vector<RunRequest> requests);  // after the debounce delay
  void startNow(std::vector<RunRequest> requests);
  void cancel();
  bool isBusy() const { return running_ > 0 || pending_; }
  int finishedCount() const { return finished_count_; }

 signals:
  void batchStarted(int runs);
  void progressChanged(double fraction, const QString& stage);
  void runFinished(std::shared_ptr<locstudio::RunRecord> record);
  void runFailed(const QString& message);
  void batchFinished();

 private:
  void launchPending();
  void onWorkerDone(int generation, int slot, std::shared_ptr<RunRecord> record, QString error);
  void onWorkerProgress(int generation, int slot, double fraction);

  QThreadPool* pool_;
  QTimer* debounce_;
  std::vector<RunRequest> pending_requests_;
  bool pending_ = false;
  int generation_ = 0;
  int running_ = 0;
  int next_id_ = 1;
  int finished_count_ = 0;
  std::vector<double> fractions_;
  CancelToken cancel_;
};

}  // namespace locstudio
