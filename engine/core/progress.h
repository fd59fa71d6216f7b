#pragma once
// Progress reporting and cooperative cancellation for long engine calls.

#include <atomic>
#include <chrono>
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

// A sub-step's progress mapped into [lo, hi] of the caller's bar (empty
// when `progress` is).
inline ProgressFn ProgressSlice(const ProgressFn& progress, double lo, double hi) {
  if (!progress) return {};
  return [progress, lo, hi](double f, std::string_view stage) { progress(lo + (hi - lo) * f, stage); };
}

// Wall seconds since `t0` (the timings engine calls report).
inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace locstudio
