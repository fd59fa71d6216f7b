#pragma once
// Helpers shared by the tests: where the real datasets are, and temporary
// folders.

#include <filesystem>
#include <string>

namespace locstudio::testing {

// The real-data folder: $LOCSTUDIO_DATA_DIR, else ../shared/data from the
// repository root. Empty when absent.
std::filesystem::path DataDir();

// Skips the calling test with a message when the data folder or `relative`
// inside it is missing; fails instead when LOCSTUDIO_REQUIRE_DATA=1 (CI).
// Use: LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
#define LS_REQUIRE_DATA(relative)                                   \
  do {                                                              \
    std::string ls_why_;                                            \
    if (!::locstudio::testing::DataAvailable(relative, &ls_why_)) { \
      if (::locstudio::testing::DataRequired()) FAIL() << ls_why_;  \
      GTEST_SKIP() << ls_why_;                                      \
    }                                                               \
  } while (false)

bool DataAvailable(const std::string& relative, std::string* why);
bool DataRequired();
std::filesystem::path DataPath(const std::string& relative);

// A fresh empty folder under the system temp dir, removed when destroyed.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Writes `content` to `path` (test fixtures).
void WriteText(const std::string& path, const std::string& content);

// What a shell command printed (stdout and stderr together) and its exit
// code (-1 when it did not exit normally).
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult RunCommand(const std::string& command);

}  // namespace locstudio::testing
