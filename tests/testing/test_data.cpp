#include "tests/testing/test_data.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

namespace locstudio::testing {

std::filesystem::path DataDir() {
  if (const char* env = std::getenv("LOCSTUDIO_DATA_DIR"); env != nullptr && *env != '\0') return env;
  if (const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR"); src != nullptr && *src != '\0') {
    return std::filesystem::path(src) / ".." / "shared" / "data";
  }
  return std::filesystem::path(LOCSTUDIO_SOURCE_DIR_DEFAULT) / ".." / "shared" / "data";
}

bool DataRequired() {
  const char* env = std::getenv("LOCSTUDIO_REQUIRE_DATA");
  return env != nullptr && std::string(env) == "1";
}

std::filesystem::path DataPath(const std::string& relative) { return DataDir() / relative; }

bool DataAvailable(const std::string& relative, std::string* why) {
  const auto p = DataPath(relative);
  if (std::filesystem::exists(p)) return true;
  if (why != nullptr) *why = "real data not found: " + p.string() + " (set LOCSTUDIO_DATA_DIR to the data folder)";
  return false;
}

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto p = std::filesystem::temp_directory_path() / ("locstudio-test-" + std::to_string(rd()));
    if (std::filesystem::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  std::abort();
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void WriteText(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace locstudio::testing
