#include "app/batch/output.h"

#include <cstdio>
#include <filesystem>

#include "app/batch/exit_codes.h"
#include "engine/core/file_util.h"

namespace locstudio::batch {

int Fail(const Status& status) {
  std::fprintf(stderr, "locstudio-batch: %s\n", status.ToString().c_str());
  return ExitCodeFor(status);
}

Status EnsureOutputDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    return IoError(dir + ": cannot create output folder" + (ec ? ": " + ec.message() : ""));
  }
  return Status::Ok();
}

Status WriteOutput(const std::string& dir, const std::string& name, const std::string& content) {
  return WriteFileAtomic((std::filesystem::path(dir) / name).string(), content);
}

}  // namespace locstudio::batch
