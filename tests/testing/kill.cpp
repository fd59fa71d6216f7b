#include "tests/testing/kill.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/core/published_output.h"

namespace locstudio::testing {

bool KilledAfter(long n, const std::function<Status()>& write) {
  const pid_t pid = fork();
  if (pid == 0) {
    KillAfterRenameForTesting(n);
    ::_exit(write().ok() ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0)) << "rename " << n;
  return WIFSIGNALED(status);
}

}  // namespace locstudio::testing
