#pragma once
// Publishing a multi-file output (a dataset folder, a report, a stored run,
// the studio's recovery folder) as one: a reader sees the whole previous
// version or the whole new one, never a mix, whenever the writer is killed.
//
// Design (docs/architecture.md, "Publishing outputs"):
//  1. Begin() makes a staging folder beside the target,
//       <parent>/.locstudio-staging-<pid>-<n>-<name>/
//     and holds an flock on <staging>.lock for the writer's lifetime. With
//     Start::kCopyOfCurrent the staging folder starts as a hard-linked copy
//     of the current version (files the writer does not rewrite stay; the
//     writer replaces files only by rename, WriteFileAtomic, never in place,
//     so the current version is not touched through the links).
//  2. The writer puts every file into staging().
//  3. Publish() fsyncs the staging folders, swaps staging and target with one
//     renameat2(RENAME_EXCHANGE) (a plain rename when there is no target),
//     fsyncs the parent folder, then removes the previous version (now at the
//     staging path). Until the swap the target is the previous version;
//     after it, the new one.
//     Where the file system has no RENAME_EXCHANGE, the target is renamed
//     aside to <parent>/.locstudio-previous-<pid>-<n>-<name> first: for that
//     instant there is no target, and a kill there leaves the previous
//     version aside, which the next RemoveStaleStaging() of the parent puts
//     back.
//  4. A writer that ends without Publish() (an error, an exception) removes
//     its staging folder in the destructor.
//
// Leftovers of killed processes (staging folders, their locks, "previous"
// folders and WriteFileAtomic's "<file>.tmp.<pid>" temporaries) are removed
// by RemoveStaleStaging(dir), which Begin() runs on the parent and
// WriteFileAtomic on each folder it writes to (once per folder and
// process): an entry goes when its pid is not alive and nobody holds its
// lock, so a reused pid (another process, another pid namespace) is safe.
//
// The process keeps a list of the staging folders it holds, so that a
// SIGTERM or SIGINT handler (locstudio-batch) can remove them with
// RemoveOwnStaging() before exiting.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

class PublishedOutput {
 public:
  enum class Start {
    kEmpty,          // the new version holds only what the writer writes
    kCopyOfCurrent,  // the new version starts as the current one
  };
  // `target` is a folder (it need not exist; its parent is created). Errors:
  // the target is a file, is the working folder or holds it, or the staging
  // folder cannot be made.
  static Expected<std::unique_ptr<PublishedOutput>> Begin(const std::string& target, Start start);
  ~PublishedOutput();
  PublishedOutput(const PublishedOutput&) = delete;
  PublishedOutput& operator=(const PublishedOutput&) = delete;

  const std::string& target() const { return target_; }
  const std::string& staging() const { return staging_; }
  // Moves staging() into place as one rename; see the header comment.
  Status Publish();

 private:
  PublishedOutput() = default;
  std::string target_, staging_, lock_path_;
  int lock_fd_ = -1;
  bool published_ = false;
};

// Removes what killed locstudio processes left directly in `dir` (see the
// header comment) and puts back a previous version left aside. Never fails;
// what cannot be removed stays.
void RemoveStaleStaging(const std::string& dir);

// Removes every staging folder this process holds now (a signal handler's
// last act; not async-signal-safe, run it from a thread that waits for the
// signal).
void RemoveOwnStaging();

// Called after each publishing rename (WriteFileAtomic, PublishedOutput).
// Test hook: with LOCSTUDIO_KILL_AFTER_RENAME=N in the environment the
// process SIGKILLs itself right after its Nth such rename, which is how the
// kill tests stop a writer between any two of its renames.
void AfterRename();
// The same from a test (a forked child); 0 turns it off.
void KillAfterRenameForTesting(long n);

// fsync of a folder, so that renames into it survive a power cut.
Status FsyncFolder(const std::string& dir);

// True when `path` lies inside a staging folder (its renames need no folder
// fsync of their own: Publish() makes them durable).
bool InsideStaging(const std::string& path);

}  // namespace locstudio
