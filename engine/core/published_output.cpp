#include "engine/core/published_output.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "engine/core/file_util.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kStagingPrefix = ".locstudio-staging-";
constexpr std::string_view kPreviousPrefix = ".locstudio-previous-";

// The staging folders this process holds (for RemoveOwnStaging).
std::mutex& OwnMutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& Own() {
  static std::set<std::string> s;
  return s;
}

std::string Errno() { return std::strerror(errno); }

bool StartsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// The pid in "<prefix><pid>-..." or "<file>.tmp.<pid>"; 0 when there is none.
pid_t PidOf(std::string_view digits) {
  pid_t pid = 0;
  std::size_t i = 0;
  for (; i < digits.size() && digits[i] >= '0' && digits[i] <= '9' && i < 9; ++i) pid = pid * 10 + (digits[i] - '0');
  return i == 0 ? 0 : pid;
}

bool Alive(pid_t pid) { return pid > 0 && (::kill(pid, 0) == 0 || errno != ESRCH); }

// True when nobody holds an flock on `path` (or it does not exist).
bool Unlocked(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

// "<name>.tmp.<pid>": the pid; 0 when `name` is not such a temporary.
pid_t TemporaryPid(const std::string& name) {
  const std::size_t dot = name.rfind(".tmp.");
  if (dot == std::string::npos || dot == 0) return 0;
  const std::string_view digits = std::string_view(name).substr(dot + 5);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos) return 0;
  return PidOf(digits);
}

// ".locstudio-previous-<pid>-<n>-<name>": the target it was moved aside from.
std::string PreviousTarget(const std::string& name) {
  std::size_t dash = name.find('-', kPreviousPrefix.size());
  if (dash != std::string::npos) dash = name.find('-', dash + 1);
  return dash == std::string::npos ? std::string() : name.substr(dash + 1);
}

// A hard-linked copy of the tree `from` in `to` (a copy where links fail),
// without staging folders and temporaries.
Status CloneTree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(from, ec)) {
    const std::string name = entry.path().filename().string();
    if (StartsWith(name, kStagingPrefix) || StartsWith(name, kPreviousPrefix) || TemporaryPid(name) != 0) continue;
    const fs::path dst = to / name;
    if (entry.is_symlink(ec)) {
      fs::copy_symlink(entry.path(), dst, ec);
    } else if (entry.is_directory(ec)) {
      fs::create_directory(dst, entry.path(), ec);
      if (!ec) LS_RETURN_IF_ERROR(CloneTree(entry.path(), dst));
    } else if (::link(entry.path().c_str(), dst.c_str()) != 0) {
      fs::copy_file(entry.path(), dst, ec);
    }
    if (ec) return IoError(entry.path().string() + ": cannot carry into the new version: " + ec.message());
  }
  if (ec) return IoError(from.string() + ": cannot list: " + ec.message());
  return Status::Ok();
}

// fsync of `dir` and every folder below it.
Status FsyncTree(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_directory(ec) && !it->is_symlink(ec)) LS_RETURN_IF_ERROR(FsyncFolder(it->path().string()));
  }
  return FsyncFolder(dir.string());
}

// Swaps `from` and `to` atomically; false (errno set) when it cannot.
bool Exchange(const std::string& from, const std::string& to) {
#ifdef RENAME_EXCHANGE
  return ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0;
#else
  errno = ENOSYS;
  return false;
#endif
}

Status CheckTarget(const fs::path& target) {
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    return IoError(target.string() + ": exists and is not a folder");
  }
  const std::string cwd = fs::current_path(ec).string();
  const std::string t = target.string();
  if (!ec && (cwd == t || StartsWith(cwd, t + "/"))) {
    return IoError(t + ": is the working folder or holds it; give a folder of its own for the output");
  }
  return Status::Ok();
}

}  // namespace

Expected<std::unique_ptr<PublishedOutput>> PublishedOutput::Begin(const std::string& target, Start start) {
  if (target.empty()) return InvalidArgument("no output folder given");
  std::error_code ec;
  fs::path t = fs::absolute(target, ec).lexically_normal();
  if (!t.has_filename()) t = t.parent_path();
  if (fs::is_symlink(t, ec)) t = fs::canonical(t, ec);  // publish where the link points
  LS_RETURN_IF_ERROR(CheckTarget(t));
  const fs::path parent = t.parent_path();
  fs::create_directories(parent, ec);
  if (ec) return IoError(parent.string() + ": cannot create folder: " + ec.message());
  RemoveStaleStaging(parent.string());

  static std::atomic<int> counter{0};
  std::unique_ptr<PublishedOutput> out(new PublishedOutput());
  out->target_ = t.string();
  const std::string name = t.filename().string().substr(0, 120);
  out->staging_ = (parent / (std::string(kStagingPrefix) + std::to_string(::getpid()) + "-" +
                             std::to_string(++counter) + "-" + name))
                      .string();
  out->lock_path_ = out->staging_ + ".lock";
  out->lock_fd_ = ::open(out->lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (out->lock_fd_ < 0 || ::flock(out->lock_fd_, LOCK_EX) != 0) {
    return IoError(out->lock_path_ + ": cannot create the staging lock: " + Errno());
  }
  {
    std::lock_guard lock(OwnMutex());
    Own().insert(out->staging_);
  }
  const bool copy = start == Start::kCopyOfCurrent && fs::is_directory(t, ec);
  if (!fs::create_directory(out->staging_, ec) || ec) {
    return IoError(out->staging_ + ": cannot create the staging folder: " + ec.message());
  }
  if (copy) {
    fs::permissions(out->staging_, fs::status(t, ec).permissions(), ec);
    LS_RETURN_IF_ERROR(CloneTree(t, out->staging_));
  }
  return out;
}

PublishedOutput::~PublishedOutput() {
  std::error_code ec;
  if (!published_ && !staging_.empty()) fs::remove_all(staging_, ec);
  {
    std::lock_guard lock(OwnMutex());
    Own().erase(staging_);
  }
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
  }
}

Status PublishedOutput::Publish() {
  if (published_) return InvalidArgument(target_ + ": already published");
  LS_RETURN_IF_ERROR(FsyncTree(staging_));
  const std::string parent = fs::path(target_).parent_path().string();
  std::error_code ec;
  const bool had_target = fs::exists(target_, ec);
  if (!had_target) {
    if (std::rename(staging_.c_str(), target_.c_str()) != 0) return IoError(target_ + ": cannot publish: " + Errno());
  } else if (!Exchange(staging_, target_)) {
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) {
      return IoError(target_ + ": cannot publish: " + Errno());
    }
    // No RENAME_EXCHANGE here: the previous version goes aside first.
    const fs::path aside = fs::path(parent) / (std::string(kPreviousPrefix) +
                                               fs::path(staging_).filename().string().substr(kStagingPrefix.size()));
    if (std::rename(target_.c_str(), aside.c_str()) != 0) return IoError(target_ + ": cannot move aside: " + Errno());
    AfterRename();
    if (std::rename(staging_.c_str(), target_.c_str()) != 0) {
      const std::string err = Errno();
      std::rename(aside.c_str(), target_.c_str());
      return IoError(target_ + ": cannot publish: " + err);
    }
    AfterRename();
    published_ = true;
    LS_RETURN_IF_ERROR(FsyncFolder(parent));
    fs::remove_all(aside, ec);
    return Status::Ok();
  }
  published_ = true;
  AfterRename();
  LS_RETURN_IF_ERROR(FsyncFolder(parent));
  if (had_target) fs::remove_all(staging_, ec);  // the previous version
  return Status::Ok();
}

void RemoveStaleStaging(const std::string& dir) {
  std::error_code ec;
  std::vector<fs::path> stale, previous;
  for (const auto& entry : fs::directory_iterator(dir.empty() ? "." : dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (StartsWith(name, kStagingPrefix)) {
      const std::string base = name.size() > 5 && name.substr(name.size() - 5) == ".lock"
                                   ? entry.path().string().substr(0, entry.path().string().size() - 5)
                                   : entry.path().string();
      if (!Alive(PidOf(std::string_view(name).substr(kStagingPrefix.size()))) && Unlocked(base + ".lock")) {
        stale.push_back(entry.path());
      }
    } else if (StartsWith(name, kPreviousPrefix)) {
      if (!Alive(PidOf(std::string_view(name).substr(kPreviousPrefix.size())))) previous.push_back(entry.path());
    } else if (const pid_t pid = TemporaryPid(name); pid != 0 && !Alive(pid) && Unlocked(entry.path().string())) {
      stale.push_back(entry.path());
    }
  }
  for (const auto& p : stale) fs::remove_all(p, ec);
  for (const auto& p : previous) {
    const fs::path target = p.parent_path() / PreviousTarget(p.filename().string());
    if (target != p.parent_path() && !fs::exists(target, ec)) {
      fs::rename(p, target, ec);  // killed between the two renames: the previous version is the current one
    } else {
      fs::remove_all(p, ec);
    }
  }
}

void RemoveOwnStaging() {
  std::lock_guard lock(OwnMutex());
  std::error_code ec;
  for (const auto& dir : Own()) {
    // Renamed first, so a worker still writing by path into the folder
    // fails instead of adding entries while it is being removed (which
    // would leave it behind, not empty); the new name keeps the staging
    // prefix, so RemoveStaleStaging takes whatever survives.
    const std::string doomed = dir + ".removing";
    fs::rename(dir, doomed, ec);
    fs::remove_all(ec ? dir : doomed, ec);
    fs::remove(dir + ".lock", ec);
  }
}

Status FsyncFolder(const std::string& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return IoError(dir + ": cannot open the folder to flush it: " + Errno());
  const int rc = ::fsync(fd);
  const std::string err = rc != 0 ? Errno() : "";
  ::close(fd);
  if (rc != 0 && err != std::strerror(EINVAL)) return IoError(dir + ": cannot flush the folder: " + err);
  return Status::Ok();
}

bool InsideStaging(const std::string& path) {
  return path.find(std::string("/") + std::string(kStagingPrefix)) != std::string::npos ||
         StartsWith(path, kStagingPrefix);
}

}  // namespace locstudio
