#pragma once
// INTERNAL to engine/io (the native dataset writer): a fast PNG encoder for
// the images a dataset holds in memory (simulated RGB-D frames). One fixed
// filter per image (Sub for 8-bit, Up for 16-bit samples) instead of
// libpng's per-row adaptive filter search, then by `zlib_level`:
//   0     stored scanlines (no compression: a copy and the checksums);
//   1     literal-only Huffman coding (deflate_huffman.h): on the noisy
//         simulated frames about as small as zlib level 1 with run-length
//         matching, at a small multiple of level 0's time;
//   2..9  zlib at that level with run-length matching (Z_RLE).
// Any PNG reader reads them (PNG spec, ISO/IEC 15948, sections 9 and 11).

#include <string>

#include "engine/core/status.h"
#include "engine/sensors/image.h"

namespace locstudio {

// 1 channel (grey) or 3 (RGB), kU8 or kU16. The file bytes go to `*png`
// (its capacity is reused; scratch buffers are kept per thread, so encoding
// many frames does not allocate per frame).
Status EncodePngFast(const Image& image, int zlib_level, std::string* png);

}  // namespace locstudio
