#pragma once
// The studio tests' project: a copy of projects/dynamic-corridor whose
// simulated log is cut to a few seconds, so a test's runs take seconds.

#include <filesystem>
#include <string>

#include "engine/core/file_util.h"
#include "tests/testing/test_data.h"

namespace locstudio::testing {

// Copies the project to `to` with `scenario.duration=<seconds>`; false when
// it cannot (the bundled project no longer sets scenario.duration).
inline bool CopyCorridorProject(const std::filesystem::path& to, int seconds) {
  std::filesystem::copy(std::filesystem::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/dynamic-corridor", to);
  auto text = ReadFileToString((to / "project.yaml").string());
  if (!text.ok()) return false;
  std::string yaml = *text;
  const std::string from = "scenario.duration=";
  const auto at = yaml.find(from);
  if (at == std::string::npos) return false;
  const auto digits = yaml.find_first_not_of("0123456789.", at + from.size());
  yaml.replace(at, digits - at, from + std::to_string(seconds));
  WriteText((to / "project.yaml").string(), yaml);
  return true;
}

}  // namespace locstudio::testing
