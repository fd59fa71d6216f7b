#pragma once
// SHA-256 (FIPS 180-4) of bytes, files and folders, as lowercase hex, for
// the report manifest, the reuse check and the map YAML's image_sha256.

#include <string>
#include <string_view>

#include "engine/core/status.h"

namespace locstudio {

std::string Sha256Hex(std::string_view bytes);
// A file's bytes; a folder: the hash of "relative/path\0<file hash>\n" over
// its regular files in sorted path order (so it names every file it covers).
Expected<std::string> Sha256OfPath(const std::string& path);

}  // namespace locstudio
