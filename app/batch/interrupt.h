#pragma once
// SIGTERM and SIGINT in locstudio-batch: stop, remove the partial outputs
// (the staging folders this process holds, engine/core/published_output.h)
// and exit with 128 + the signal's number (143, 130), the shell's convention.
// The previous version of every output stays as it was.

namespace locstudio::batch {

// Blocks the two signals in the calling thread (and so in every thread it
// starts later) and starts the thread that waits for them. Call first in
// main, before any other thread exists.
void HandleInterrupts();

// The exit code main should return: `code`, unless a signal arrived, in
// which case this waits for the signal thread's own exit (128 + signal).
// The clean-up removes the staging folders under a running command, whose
// write then fails: without the wait, main could return that output error
// (3) before the signal thread exits with 143.
int ExitCodeUnlessInterrupted(int code);

}  // namespace locstudio::batch
