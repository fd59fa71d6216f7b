#pragma once
// Whole-file helpers. Writes are atomic: a temporary file beside the target,
// flushed to disk, then renamed over it, so a crash never leaves half a file.

#include <string>
#include <string_view>

#include "engine/core/status.h"

namespace locstudio {

Expected<std::string> ReadFileToString(const std::string& path);
Status WriteFileAtomic(const std::string& path, std::string_view content);

}  // namespace locstudio
