#pragma once
// Kill tests: run a writer in a forked child that SIGKILLs itself right
// after its nth publishing rename (engine/core/published_output.h's
// KillAfterRenameForTesting), so a test can check what a reader finds after
// a kill at every step of a write.

#include <functional>

#include "engine/core/status.h"

namespace locstudio::testing {

// True when the child was killed; false when `write` completed first (with
// fewer than n renames). A child that failed otherwise fails the test.
bool KilledAfter(long n, const std::function<Status()>& write);

}  // namespace locstudio::testing
