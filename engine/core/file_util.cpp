#include "engine/core/file_util.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "engine/core/published_output.h"

namespace locstudio {

Expected<std::string> ReadFileToString(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFound(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) return IoError(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return IoError(path + ": cannot open for reading: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return IoError(path + ": read failed");
  return ss.str();
}

namespace {

// RemoveStaleStaging once per folder and process: the folders written to
// so far.
void RemoveStaleOnce(const std::string& dir) {
  static std::mutex mutex;
  static std::set<std::string> done;
  {
    std::lock_guard lock(mutex);
    if (!done.insert(dir).second) return;
  }
  RemoveStaleStaging(dir);
}

}  // namespace

namespace {

std::atomic<long>& KillAfter() {
  static std::atomic<long> n{[] {
    const char* v = std::getenv("LOCSTUDIO_KILL_AFTER_RENAME");
    return v == nullptr ? 0L : std::strtol(v, nullptr, 10);
  }()};
  return n;
}

std::atomic<long> g_renames{0};

}  // namespace

void AfterRename() {
  const long kill_after = KillAfter().load();
  if (kill_after > 0 && ++g_renames == kill_after) ::kill(::getpid(), SIGKILL);
}

void KillAfterRenameForTesting(long n) {
  g_renames = 0;
  KillAfter() = n;
}

Status WriteFileAtomic(const std::string& path, std::string_view content) {
  const std::filesystem::path target(path);
  std::error_code ec;
  const std::string dir = target.parent_path().string();
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), ec);
  if (!InsideStaging(path)) RemoveStaleOnce(dir);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return IoError(path + ": cannot create temporary file: " + std::strerror(errno));
  ::flock(fd, LOCK_EX);  // RemoveStaleStaging leaves a locked temporary alone
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string err = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      return IoError(path + ": write failed: " + err);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmp.c_str());
    return IoError(path + ": flush failed: " + err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmp.c_str());
    return IoError(path + ": rename failed: " + err);
  }
  AfterRename();
  // The rename publishes the file: make it survive a power cut. Inside a
  // staging folder PublishedOutput::Publish does that for all files at once.
  if (!InsideStaging(path)) return FsyncFolder(dir);
  return Status::Ok();
}

}  // namespace locstudio
