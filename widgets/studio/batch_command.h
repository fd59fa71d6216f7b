#pragma once
// The locstudio-batch command line that reproduces the studio's runs
// ("Copy batch command"): `report PROJECT [--param-set NAME]` for a project
// file (the batch tool reads the mask and the parameter sets beside it), or
// one `localize` per pipeline for a log + map opened without a project.
// Qt-free; arguments are quoted for a POSIX shell.

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/project.h"

namespace locstudio {

struct BatchCommandInputs {
  std::string project_file;         // a project.yaml: `report`
  std::string param_set;            // a set of param_sets.yaml beside it; empty: the project's own values
  std::string log_path;             // no project file: the log ...
  std::string map_path;             // ... and the map of `localize`
  std::vector<PipelineSpec> specs;  // no project file: the pipelines to localize with
  bool masked = false;              // the studio's mask has masked cells
};

// Error when the workspace has nothing the batch tool can reproduce (a
// preset folder without project.yaml, or a mask without a project).
Expected<std::string> BatchCommand(const BatchCommandInputs& in);

// `text` quoted for a POSIX shell where it needs quoting.
std::string ShellQuote(const std::string& text);

}  // namespace locstudio
