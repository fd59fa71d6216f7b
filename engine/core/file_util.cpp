#include "engine/core/file_util.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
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

namespace {

const char* FileTypeName(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

// Opens `path` for reading after the checks of CheckInputFile; returns the
// descriptor, or -1 with *status set.
int OpenInputFile(const std::string& path, Status* status) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    *status = errno == ENOENT ? NotFound(path + ": no such file")
                              : Unreadable(path + ": cannot read: " + std::strerror(errno));
    return -1;
  }
  if (S_ISDIR(st.st_mode)) {
    *status = Unreadable(path + ": is a directory, expected a file");
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    *status = Unreadable(path + ": is " + FileTypeName(st) + ", expected a regular file");
    return -1;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) *status = Unreadable(path + ": cannot open for reading: " + std::strerror(errno));
  return fd;
}

}  // namespace

std::string ByteSizeText(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 30) && bytes % (std::size_t{1} << 30) == 0) {
    return std::to_string(bytes >> 30) + " GiB";
  }
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

Status CheckInputFile(const std::string& path) {
  Status status;
  const int fd = OpenInputFile(path, &status);
  if (fd >= 0) ::close(fd);
  return status;
}

Expected<std::string> ReadFileToString(const std::string& path, std::size_t max_bytes) {
  Status status;
  const int fd = OpenInputFile(path, &status);
  if (fd < 0) return status;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    return Unreadable(path + ": larger than " + ByteSizeText(max_bytes));
  }
  // Read up to one byte past the limit: the size on disk may change meanwhile.
  std::string content;
  char buf[1 << 16];
  while (content.size() <= max_bytes) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string err = std::strerror(errno);
      ::close(fd);
      return Unreadable(path + ": read failed: " + err);
    }
    if (n == 0) break;
    content.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (content.size() > max_bytes) return Unreadable(path + ": larger than " + ByteSizeText(max_bytes));
  return content;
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

namespace locstudio {

std::string ExpandEnvPath(const std::string& path, std::string* unset) {
  std::string out;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t open = path.find("${", i);
    const std::size_t close = open == std::string::npos ? std::string::npos : path.find('}', open + 2);
    if (close == std::string::npos) {
      out += path.substr(i);
      break;
    }
    out += path.substr(i, open - i);
    const std::string inner = path.substr(open + 2, close - open - 2);
    const std::size_t dash = inner.find(":-");
    const std::string name = inner.substr(0, dash);
    const char* value = name.empty() ? nullptr : std::getenv(name.c_str());
    if (value != nullptr && *value != '\0') {
      const std::filesystem::path v(value);
      out += v.is_relative() ? std::filesystem::absolute(v).lexically_normal().string() : v.string();
    } else if (dash != std::string::npos) {
      out += inner.substr(dash + 2);
    } else {
      if (unset != nullptr && unset->empty()) *unset = name;
      out += path.substr(open, close - open + 1);
    }
    i = close + 1;
  }
  return out;
}

}  // namespace locstudio
