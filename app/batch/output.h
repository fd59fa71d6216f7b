#pragma once
// Small helpers shared by the subcommands: messages and output folders.

#include <string>

#include "engine/core/status.h"

namespace locstudio::batch {

// Prints "locstudio-batch: <status message>" to stderr and returns the exit code.
int Fail(const Status& status);
// Creates the output folder (and parents); an error says which folder.
Status EnsureOutputDir(const std::string& dir);
// Writes `content` to dir/name atomically; the error names the file.
Status WriteOutput(const std::string& dir, const std::string& name, const std::string& content);

}  // namespace locstudio::batch
