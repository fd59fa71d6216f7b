#pragma once
// Progress reporting and cooperative cancellation for long engine calls.

#include <atomic>
#include <functional>
#include <memory>
#include <string_view>

namespace locstudio {

// fraction in [0, 1]; stage is a short human label ("reading log").
using ProgressFn = std::function<void(double fraction, std::string_view stage)>;

// Copies share one flag: the GUI keeps a copy and calls Cancel(); the worker
// polls cancelled() between steps.
class CancelToken {
 public:
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void Cancel() const { flag_->store(true, std::memory_order_relaxed); }
  bool cancelled() const { return flag_->load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

inline void ReportProgress(const ProgressFn& fn, double fraction, std::string_view stage) {
  if (fn) fn(fraction, stage);
}

}  // namespace locstudio
