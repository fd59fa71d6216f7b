#pragma once
// INTERNAL to engine/io (the native dataset's PNG encoder): a zlib stream
// (RFC 1950) holding one dynamic-Huffman deflate block of literals only
// (RFC 1951, 3.2.7): no string matching, so it costs two passes over the
// bytes (a histogram and the coding) yet takes filtered noisy image rows
// down to their byte entropy, as zlib's Z_HUFFMAN_ONLY strategy does, at a
// fraction of zlib's time. Every inflater reads it (the code lengths form
// complete prefix codes of at most 15 bits).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace locstudio::deflate_huffman {

// Appends the zlib stream of `data` to `*out`. When literal coding would not
// be smaller than the data, the stream holds stored blocks instead.
void Compress(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>* out);

}  // namespace locstudio::deflate_huffman
