#pragma once
// EventLoopWatch: a 5 ms QTimer heartbeat that records the largest gap
// between two beats — how long the GUI thread's event loop was blocked —
// both in wall time and in CPU time of the GUI thread during the gap. On a
// shared machine the wall gap also contains time the thread waited for a
// core (other processes); the CPU gap is the work the GUI thread itself did
// between two beats, which is what a blocking call in our code shows up as.
// WaitUntil spins the event loop (QTest::qWait) until a condition holds.

#include <algorithm>
#include <functional>

#include <cstdio>
#include <ctime>

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QTest>
#include <QTimer>

namespace locstudio::testing {

// A margin only a real regression exceeds: a pipeline run on the GUI thread
// costs 0.3-2 s of CPU on these projects, while the largest step the GUI
// thread itself takes is a map frame that uploads the grid on llvmpipe
// (software GL, here and in CI): 50-100 ms of CPU, up to 153 ms seen on a
// loaded machine. The time itself is measured in bench_gui_tuning and
// bench_map_view, not here.
constexpr double kGuiBlockedMs = 300.0;

class EventLoopWatch {
 public:
  EventLoopWatch() {
    timer_.setInterval(5);
    QObject::connect(&timer_, &QTimer::timeout, [this] { Beat(); });
  }
  void Start() {
    max_gap_ms_ = max_cpu_gap_ms_ = 0;
    clock_.start();
    last_ms_ = 0;
    last_cpu_ms_ = ThreadCpuMs();
    timer_.start();
  }
  // Returns the largest CPU gap; max_wall_gap_ms() has the wall-time one.
  double Stop() {
    Beat();
    timer_.stop();
    return max_cpu_gap_ms_;
  }
  double max_wall_gap_ms() const { return max_gap_ms_; }
  double max_cpu_gap_ms() const { return max_cpu_gap_ms_; }

 private:
  void Beat() {
    const qint64 now = clock_.elapsed();
    if (now - last_ms_ > 80 && qEnvironmentVariableIsSet("LOCSTUDIO_TRACE")) {
      std::fprintf(stderr, "gap %lld ms ending at %lld\n", now - last_ms_,
                   QDateTime::currentMSecsSinceEpoch() % 100000);
    }
    max_gap_ms_ = std::max(max_gap_ms_, static_cast<double>(now - last_ms_));
    last_ms_ = now;
    const double cpu = ThreadCpuMs();
    max_cpu_gap_ms_ = std::max(max_cpu_gap_ms_, cpu - last_cpu_ms_);
    last_cpu_ms_ = cpu;
  }
  static double ThreadCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 last_ms_ = 0;
  double max_gap_ms_ = 0;
  double last_cpu_ms_ = 0;
  double max_cpu_gap_ms_ = 0;
};

// Processes events until `done` or `timeout_ms`; true when done.
inline bool WaitUntil(const std::function<bool()>& done, int timeout_ms = 60000) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout_ms) return false;
    QTest::qWait(5);
  }
  return true;
}

}  // namespace locstudio::testing
