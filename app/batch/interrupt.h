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

}  // namespace locstudio::batch
