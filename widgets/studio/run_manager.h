#pragma once
// RunManager: runs localization pipelines off the GUI thread, one job per
// pipeline. schedule() starts the requests after a debounce delay; a newer
// request for a pipeline replaces its pending one and cancels its running
// one (the other pipelines' runs go on), so a stale run never reports.
// Progress and results arrive on the GUI thread; a failed run is a record
// with its error, a cancelled or superseded one says so. A run over several
// seeds (runSeeds) runs its seeds side by side, each as its own job, and
// reports once, when the last seed is done: one record with the seeds'
// mean metrics (seed_group.h).

#include <map>
#include <memory>
#include <string>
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
  // The requests (one spec, each with another seed) as one run over seeds,
  // started now; returns its group number. No other request supersedes it.
  int runSeeds(std::vector<RunRequest> requests);
  // Cancels every pending and running run (runCancelled for each).
  void cancel();
  bool isBusy() const { return activeCount() > 0; }
  // Runs pending (waiting for the debounce) or running.
  int activeCount() const { return static_cast<int>(pending_.size() + running_.size()); }
  std::vector<std::string> activePipelines() const;
  int finishedCount() const { return finished_count_; }

 signals:
  void runStarted(int id, const QString& pipeline);
  // Mean progress of the running runs, and how many are active.
  void progressChanged(double fraction, int active);
  void runFinished(std::shared_ptr<locstudio::RunRecord> record);
  // A run that failed: a record without a result, with its error.
  void runFailed(std::shared_ptr<locstudio::RunRecord> record);
  // why: "cancelled", "cancelled before it started" (id 0) or "superseded"
  // (a newer request for the pipeline).
  void runCancelled(int id, const QString& pipeline, const QString& why);
  void activeChanged(int active);
  void allFinished();  // nothing pending or running any more

 private:
  struct Job {
    int id = 0;
    CancelToken cancel;
    double fraction = 0.0;
    int group = 0;  // > 0: a seed of that run over seeds
  };
  void launchPending();
  void launch(RunRequest request);
  void cancelRunning(const std::string& pipeline, const QString& why);
  void onWorkerDone(int id, const std::string& pipeline, std::shared_ptr<RunRecord> record, QString error);
  // A seed of group `group` is done (`error`: it failed); reports the group when it was the last.
  void seedDone(int group, std::shared_ptr<RunRecord> record, const QString& error);
  void onWorkerProgress(int id, const std::string& pipeline, double fraction);
  void emitProgress();
  void changed();

  QThreadPool* pool_;
  QTimer* debounce_;
  struct SeedGroup {
    std::size_t expected = 0;
    std::vector<std::shared_ptr<RunRecord>> done;
    std::vector<std::string> errors;
  };
  std::map<std::string, RunRequest> pending_;  // by job key: the pipeline name, or its name and seed in a group
  std::map<std::string, Job> running_;         // by job key
  std::map<int, SeedGroup> groups_;            // runs over seeds under way
  int next_id_ = 1;
  int next_group_ = 1;
  int finished_count_ = 0;
};

}  // namespace locstudio
