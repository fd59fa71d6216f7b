#pragma once
// INTERNAL to engine/io (the native dataset's PNG encoder): a zlib stream
// (RFC 1950) holding one dynamic-Huffman deflate block of literals only
// (RFC 1951, 3.2.7): no string matching, so it costs two passes over the
// bytes (a histogram and the coding) yet takes filtered noisy image rows
// down to their byte entropy, as zlib's Z_HUFFMAN_ONLY strategy does, at a
// fraction of zlib's time. Every inflater reads it (the code lengths form
// complete prefix codes of at most 15 bits).
//
// Kept over the packaged deflaters because bench_png_deflate shows it: on a
// simulated 640 x 480 frame (colour / 16-bit depth, filtered rows), median
// CPU time 3.6 / 2.5 ms against zlib Z_HUFFMAN_ONLY's 13.1 / 10.0 ms and
// libdeflate level 1's 7.9 / 6.7 ms; its output is within 1 % of zlib's,
// 7 % smaller (colour) and 2 % larger (depth) than libdeflate's (figures in
// native_dataset_png.h).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace locstudio::deflate_huffman {

// Appends the zlib stream of `data` to `*out`. When literal coding would not
// be smaller than the data, the stream holds stored blocks instead.
void Compress(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>* out);

}  // namespace locstudio::deflate_huffman
