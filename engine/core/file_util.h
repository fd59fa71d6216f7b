#pragma once
// Whole-file helpers. Writes are atomic: a temporary file beside the target,
// flushed to disk, then renamed over it, so a crash never leaves half a file.
// Reads are bounded: only regular files, and no more than a limit, so that
// /dev/zero, a FIFO or a huge file is an error that names it, not an
// allocation of gigabytes.

#include <cstddef>
#include <string>
#include <string_view>

#include "engine/core/status.h"

namespace locstudio {

// Text configs (parameter YAML, scenarios, projects, parameter sets): a
// hand-written file of megabytes is a mistake.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;
// Anything else read whole (map images, run records).
inline constexpr std::size_t kMaxWholeFileBytes = std::size_t{1} << 30;

// "1 MiB", "1 GiB", "512 bytes": a limit as messages print it.
std::string ByteSizeText(std::size_t bytes);

// OK when `path` is a regular file that can be opened for reading; else
// NotFound (missing) or Unreadable ("is a directory", "not a regular file
// (a FIFO)", "cannot open for reading: Permission denied"), naming the file.
Status CheckInputFile(const std::string& path);

// The file's bytes; Unreadable "FILE: larger than LIMIT" past `max_bytes`.
Expected<std::string> ReadFileToString(const std::string& path, std::size_t max_bytes = kMaxWholeFileBytes);
Status WriteFileAtomic(const std::string& path, std::string_view content);

// A path as written in a project or study file with `${NAME}` and
// `${NAME:-default}` replaced: NAME's value from the environment, or the
// default when NAME is unset or empty (a data folder that differs between
// machines: `${LOCSTUDIO_DATA_DIR:-../data}/carmen/intel-corrected.log.gz`).
// A relative value taken from the environment is made absolute against the
// working directory (where it was set); a default is left as written, so it
// stays relative to the file that holds it. A name that is unset and has no
// default is left as written and, when `unset` is given, named there (the
// first one). Text without "${" comes back unchanged.
std::string ExpandEnvPath(const std::string& path, std::string* unset = nullptr);

}  // namespace locstudio
