#pragma once
// The key of one study run (StudyRunKey in study_runner.h) in its two
// halves, so a study hashes a project's files (a log of megabytes) once
// per project and seed rather than once per run:
//   StudyProjectFilesKey: project.yaml, the scenario and the scenarios it
//     is based on, the map and its image, the mask, the log, the GT points,
//     each by its SHA-256, as text;
//   StudyRunKeyOfFiles: that text with the program (version, build), the
//     seed and the pipeline's parameters as its factory sees them, hashed.

#include <string>

#include "engine/core/status.h"
#include "engine/pipeline/registry.h"
#include "engine/project/project.h"

namespace locstudio {

Expected<std::string> StudyProjectFilesKey(const Project& project);
Expected<std::string> StudyRunKeyOfFiles(const std::string& files, const PipelineSpec& spec, int seed,
                                         const LocalizerRegistry& registry);

}  // namespace locstudio
