#pragma once
// What a report was made from: the program (version, git build id), the
// input files with their SHA-256, the map's cells, and per pipeline the
// parameters, seed and initial pose, and the run key (the hash of all a
// run depends on; equal keys let `report --reuse` skip the run).

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/session.h"

namespace locstudio {

struct InputHash {
  std::string
      role;  // "project", "log", "scenario", "scenario map", "map", "map image", "mask", "mask image", "gt points"
  std::string path;  // as resolved
  std::string sha256;
};

struct Manifest {
  std::string program_version;  // LOCSTUDIO_VERSION
  std::string git_id;           // `git describe --always --dirty` at configure time; empty when unknown
  std::vector<InputHash> inputs;
  std::string map_cells_sha256;       // of the grid the runs use (size, resolution, origin, cells; mask applied)
  std::string inputs_key;             // hash of the inputs a run depends on (log or simulation, map)
  std::vector<std::string> run_keys;  // per project pipeline
  std::string param_set;              // the parameter set the pipelines ran with (report --param-set), or empty
};

// Hashes the project's input files and the session's map.
Expected<Manifest> BuildManifest(const std::string& project_path, const Session& session);
// The run key of `spec` on the inputs described by `inputs_key`.
Expected<std::string> RunKey(const Session& session, const std::string& inputs_key, const PipelineSpec& spec);

std::string ProgramVersion();
std::string GitBuildId();

}  // namespace locstudio
