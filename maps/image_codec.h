#pragma once
// Images <-> encoded bytes in memory, through OpenCV's codecs (only in the
// .cpp): a hybrid map's keyframes hold their images as PNG bytes
// (maps/keyframe.h), and engine/io's image files are the same bytes on disk
// (engine/io/image_io.h reads and writes files through these).
//
// Decode: 8-bit grey stays 1 channel, 8-bit colour becomes RGB (OpenCV's
// BGR and BGRA converted, alpha dropped), 16-bit grey (a depth PNG) stays
// kU16. A PNG header announcing more than 65 536 pixels a side or 2^27
// pixels is refused before anything is allocated.

#include <string>
#include <string_view>

#include "engine/core/status.h"
#include "engine/sensors/image.h"

namespace locstudio {

// PNG bytes of `image` (1 or 3 channels, kU8 or kU16), lossless.
Expected<std::string> EncodePng(const Image& image);
// Decodes PNG (or any format OpenCV reads) bytes; `what` names them in errors
// ("map.lsmap: keyframe 12: rgb", a file's path).
Expected<Image> DecodeImage(std::string_view bytes, const std::string& what);

}  // namespace locstudio
