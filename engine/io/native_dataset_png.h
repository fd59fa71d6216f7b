#pragma once
// INTERNAL to engine/io (the native dataset writer): a fast PNG encoder for
// the images a dataset holds in memory (simulated RGB-D frames). One fixed
// filter per image (Sub for 8-bit, Up for 16-bit samples) instead of
// libpng's per-row adaptive filter search, then by `zlib_level`:
//   0     unfiltered scanlines in stored blocks (no compression), written
//         by libdeflate's level 0;
//   1     literal-only Huffman coding (deflate_huffman.h): on the noisy
//         simulated frames about as small as zlib level 1 with run-length
//         matching, at a small multiple of level 0's time;
//   2..9  zlib at that level with run-length matching (Z_RLE).
// Any PNG reader reads them (PNG spec, ISO/IEC 15948, sections 9 and 11).
//
// bench_png_deflate, one 640 x 480 frame (colour / 16-bit depth), median
// CPU ms of 9-15 repetitions (2 cores at load ~10-12, so wall times were
// not comparable; CPU times were):
//   level 0: libdeflate 0.43 / 0.54, zlib level 0 0.77 / 0.72, our former
//            stored-block writer 0.70 / 0.91  -> libdeflate;
//   level 1: ours 3.6 / 2.5 (486 / 444 kB), zlib Z_HUFFMAN_ONLY 13.1 / 10.0
//            (483 / 441 kB), libdeflate level 1 7.9 / 6.7 (522 / 434 kB)
//            -> ours, 2.7-4x faster than either at the same size.

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/sensors/image.h"

namespace locstudio {

// 1 channel (grey) or 3 (RGB), kU8 or kU16. The file bytes go to `*png`
// (its capacity is reused; scratch buffers are kept per thread, so encoding
// many frames does not allocate per frame).
Status EncodePngFast(const Image& image, int zlib_level, std::string* png);

// The filtered scanlines EncodePngFast compresses at levels >= 1 (filter
// byte + filtered row per row), for an image EncodePngFast accepts.
void FilterPngScanlines(const Image& image, std::vector<unsigned char>* raw);

}  // namespace locstudio
