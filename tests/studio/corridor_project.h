#pragma once
// The studio tests' project: a copy of projects/dynamic-corridor whose
// simulated log is cut to a few seconds, so a test's runs take seconds.
//
// Without `camera` (what most tests need: the map view, editing, saving,
// the LiDAR runs) the copy is the LiDAR project the studio's tests were
// written on: camera off, the visual pipelines (vo, vacf) left out, and its
// map built from the log's ground truth (map: build: ground_truth), which
// the save tests replace with an edited file.

#include <filesystem>
#include <sstream>
#include <string>

#include "engine/core/file_util.h"
#include "tests/testing/test_data.h"

namespace locstudio::testing {

inline constexpr char kCorridorBuildLine[] =
    "  build: ground_truth     # mapped from the simulated scans at the true poses";

// Copies the project to `to` with `scenario.duration=<seconds>`; false when
// it cannot (the bundled project no longer sets scenario.duration or its map file).
inline bool CopyCorridorProject(const std::filesystem::path& to, int seconds, bool camera = false) {
  std::filesystem::copy(std::filesystem::path(LOCSTUDIO_TEST_SOURCE_DIR) / "projects/dynamic-corridor", to);
  auto text = ReadFileToString((to / "project.yaml").string());
  if (!text.ok()) return false;
  std::string yaml = *text;
  const std::string from = "scenario.duration=";
  const auto at = yaml.find(from);
  if (at == std::string::npos) return false;
  const auto digits = yaml.find_first_not_of("0123456789.", at + from.size());
  yaml.replace(at, digits - at, from + std::to_string(seconds) + (camera ? "" : ", camera.enabled=false"));
  if (!camera) {
    const std::string map_line = "  file: map.yaml";
    const auto m = yaml.find(map_line);
    if (m == std::string::npos) return false;
    yaml.replace(m, yaml.find('\n', m) - m, kCorridorBuildLine);
    std::istringstream in(yaml);
    std::string kept, line;
    while (std::getline(in, line)) {
      if (line.find("pipeline: vo") != std::string::npos || line.find("pipeline: vacf") != std::string::npos) continue;
      kept += line + "\n";
    }
    yaml = kept;
  }
  WriteText((to / "project.yaml").string(), yaml);
  return true;
}

}  // namespace locstudio::testing
