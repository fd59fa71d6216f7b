#include "app/batch/interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "engine/core/published_output.h"

namespace locstudio::batch {
namespace {

std::atomic<bool> g_interrupted{false};

}  // namespace

void HandleInterrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
  // A thread of its own waits for the signal, so the clean-up runs as
  // ordinary code, not in a signal handler.
  std::thread([set] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    g_interrupted.store(true);
    const char* text = sig == SIGTERM ? "locstudio-batch: terminated (SIGTERM); partial outputs removed\n"
                                      : "locstudio-batch: interrupted (SIGINT); partial outputs removed\n";
    RemoveOwnStaging();
    // A worker may have been writing a file into a staging folder just now;
    // a second pass takes what it made (anything left after that is a dead
    // process's and goes with the next run's RemoveStaleStaging).
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    RemoveOwnStaging();
    (void)!::write(STDERR_FILENO, text, std::strlen(text));
    ::_exit(128 + sig);
  }).detach();
}

int ExitCodeUnlessInterrupted(int code) {
  if (!g_interrupted.load()) return code;
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));  // the signal thread calls _exit
}

}  // namespace locstudio::batch
