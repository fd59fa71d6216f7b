#include "engine/io/deflate_huffman.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <queue>

namespace locstudio::deflate_huffman {

namespace {

constexpr int kSymbols = 257;  // literals 0..255 and end-of-block 256
constexpr int kEndOfBlock = 256;
constexpr int kMaxBits = 15;

// Huffman code lengths of `freq` (0 for unused symbols), at most kMaxBits:
// while the tree is too deep the counts are halved (kept >= 1) and it is
// built again, which keeps the code complete.
std::array<std::uint8_t, kSymbols> CodeLengths(std::array<std::uint64_t, kSymbols> freq) {
  std::array<std::uint8_t, kSymbols> lengths{};
  for (;;) {
    struct Node {
      std::uint64_t weight;
      int index;
    };
    const auto heavier = [](const Node& a, const Node& b) {
      return a.weight != b.weight ? a.weight > b.weight : a.index > b.index;
    };
    std::priority_queue<Node, std::vector<Node>, decltype(heavier)> heap(heavier);
    std::vector<int> parent(2 * kSymbols, -1);
    for (int s = 0; s < kSymbols; ++s) {
      if (freq[s] > 0) heap.push({freq[s], s});
    }
    int next = kSymbols;
    while (heap.size() > 1) {
      const Node a = heap.top();
      heap.pop();
      const Node b = heap.top();
      heap.pop();
      parent[a.index] = parent[b.index] = next;
      heap.push({a.weight + b.weight, next++});
    }
    int deepest = 0;
    for (int s = 0; s < kSymbols; ++s) {
      int depth = 0;
      if (freq[s] > 0) {
        for (int n = s; parent[n] >= 0; n = parent[n]) ++depth;
      }
      lengths[s] = static_cast<std::uint8_t>(depth);
      deepest = std::max(deepest, depth);
    }
    if (deepest <= kMaxBits) return lengths;
    for (auto& f : freq) {
      if (f > 0) f = std::max<std::uint64_t>(1, f >> 1);
    }
  }
}

// Canonical codes (RFC 1951, 3.2.2), bit-reversed for LSB-first output.
std::array<std::uint16_t, kSymbols> Codes(const std::array<std::uint8_t, kSymbols>& lengths) {
  std::array<int, kMaxBits + 1> count{}, next{};
  for (std::uint8_t l : lengths) ++count[l];
  count[0] = 0;
  int code = 0;
  for (int bits = 1; bits <= kMaxBits; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  std::array<std::uint16_t, kSymbols> codes{};
  for (int s = 0; s < kSymbols; ++s) {
    const int l = lengths[s];
    if (l == 0) continue;
    int c = next[l]++, reversed = 0;
    for (int i = 0; i < l; ++i, c >>= 1) reversed = (reversed << 1) | (c & 1);
    codes[s] = static_cast<std::uint16_t>(reversed);
  }
  return codes;
}

class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* out) : out_(out) {}
  // `bits` <= 32 at a time.
  void Put(std::uint32_t value, int bits) {
    acc_ |= static_cast<std::uint64_t>(value) << fill_;
    fill_ += bits;
    if (fill_ >= 32) {
      const auto word = static_cast<std::uint32_t>(acc_);
      out_[0] = static_cast<std::uint8_t>(word);
      out_[1] = static_cast<std::uint8_t>(word >> 8);
      out_[2] = static_cast<std::uint8_t>(word >> 16);
      out_[3] = static_cast<std::uint8_t>(word >> 24);
      out_ += 4;
      acc_ >>= 32;
      fill_ -= 32;
    }
  }
  // Pads to a byte; returns the end of the output.
  std::uint8_t* Finish() {
    while (fill_ > 0) {
      *out_++ = static_cast<std::uint8_t>(acc_);
      acc_ >>= 8;
      fill_ = std::max(0, fill_ - 8);
    }
    return out_;
  }

 private:
  std::uint8_t* out_;
  std::uint64_t acc_ = 0;
  int fill_ = 0;
};

void PutBigEndian32(std::uint32_t v, std::vector<std::uint8_t>* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<std::uint8_t>(v >> shift));
}

// Stored blocks of at most 65535 bytes (RFC 1951, 3.2.4).
void PutStored(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>* out) {
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, size - pos);
    out->push_back(pos + n == size ? 1 : 0);  // BFINAL, BTYPE 00, padded to the byte
    out->push_back(static_cast<std::uint8_t>(n));
    out->push_back(static_cast<std::uint8_t>(n >> 8));
    out->push_back(static_cast<std::uint8_t>(~n));
    out->push_back(static_cast<std::uint8_t>(~n >> 8));
    out->insert(out->end(), data + pos, data + pos + n);
    pos += n;
  } while (pos < size);
}

}  // namespace

void Compress(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>* out) {
  // Byte histogram, four-way so that repeated bytes do not stall on one counter.
  std::array<std::array<std::uint32_t, 256>, 4> h{};
  std::size_t i = 0;
  for (; i + 4 <= size; i += 4) {
    ++h[0][data[i]];
    ++h[1][data[i + 1]];
    ++h[2][data[i + 2]];
    ++h[3][data[i + 3]];
  }
  for (; i < size; ++i) ++h[0][data[i]];
  std::array<std::uint64_t, kSymbols> freq{};
  for (int s = 0; s < 256; ++s) freq[s] = std::uint64_t{h[0][s]} + h[1][s] + h[2][s] + h[3][s];
  freq[kEndOfBlock] = 1;
  if (size == 0) freq[0] = 1;  // a Huffman code needs two symbols
  const std::array<std::uint8_t, kSymbols> lengths = CodeLengths(freq);
  std::uint64_t bits = 0;
  for (int s = 0; s < kSymbols; ++s) bits += freq[s] * lengths[s];

  out->push_back(0x78);  // deflate, 32 K window
  out->push_back(0x01);  // fastest compression; (0x78 * 256 + 0x01) % 31 == 0
  // Header of the dynamic block: 3 + 14 + 19 * 3 bits, code lengths 259 * 4 bits.
  const std::uint64_t block_bits = 3 + 14 + 19 * 3 + 259 * 4 + bits;
  if (block_bits / 8 + 1 >= size + 5 * (size / 65535 + 1)) {
    PutStored(data, size, out);
  } else {
    const std::size_t start = out->size();
    out->resize(start + block_bits / 8 + 16);
    BitWriter w(out->data() + start);
    w.Put(1, 1);   // BFINAL
    w.Put(2, 2);   // BTYPE: dynamic Huffman
    w.Put(0, 5);   // HLIT: 257 literal/length codes
    w.Put(1, 5);   // HDIST: 2 distance codes (unused; lengths 1, 1 make a complete code)
    w.Put(15, 4);  // HCLEN: all 19 code length codes
    // Code length alphabet: 0..15 all of 4 bits (a complete code), 16..18 unused.
    static constexpr int kOrder[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    for (int s : kOrder) w.Put(s <= 15 ? 4 : 0, 3);
    std::array<std::uint8_t, 16> length_code{};  // canonical 4-bit code of length value v is v, reversed
    for (int v = 0; v < 16; ++v) {
      length_code[v] = static_cast<std::uint8_t>(((v & 1) << 3) | ((v & 2) << 1) | ((v & 4) >> 1) | ((v & 8) >> 3));
    }
    for (int s = 0; s < kSymbols; ++s) w.Put(length_code[lengths[s]], 4);
    w.Put(length_code[1], 4);
    w.Put(length_code[1], 4);
    const std::array<std::uint16_t, kSymbols> codes = Codes(lengths);
    std::array<std::uint32_t, 256> packed;  // code | length << 16
    for (int s = 0; s < 256; ++s) packed[s] = codes[s] | (std::uint32_t{lengths[s]} << 16);
    // Two literals (at most 30 bits) a Put.
    std::size_t k = 0;
    for (; k + 2 <= size; k += 2) {
      const std::uint32_t p = packed[data[k]], q = packed[data[k + 1]];
      const int lp = static_cast<int>(p >> 16);
      w.Put((p & 0xffffu) | ((q & 0xffffu) << lp), lp + static_cast<int>(q >> 16));
    }
    for (; k < size; ++k) w.Put(packed[data[k]] & 0xffffu, static_cast<int>(packed[data[k]] >> 16));
    w.Put(codes[kEndOfBlock], lengths[kEndOfBlock]);
    out->resize(static_cast<std::size_t>(w.Finish() - out->data()));
  }
  uLong adler = adler32(0L, Z_NULL, 0);
  for (std::size_t pos = 0; pos < size;) {  // uInt lengths
    const std::size_t n = std::min<std::size_t>(size - pos, 1u << 30);
    adler = adler32(adler, data + pos, static_cast<uInt>(n));
    pos += n;
  }
  PutBigEndian32(static_cast<std::uint32_t>(adler), out);
}

}  // namespace locstudio::deflate_huffman
