#include "engine/io/native_dataset_png.h"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

#include "engine/io/deflate_huffman.h"

namespace locstudio {

namespace {

void Put32(std::string* out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                     static_cast<char>(v)};
  out->append(b, 4);
}

// length, type, data, CRC over type and data (PNG spec 5.3).
void PutChunk(std::string* out, const char type[4], const unsigned char* data, std::size_t size) {
  Put32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out->size();
  out->append(type, 4);
  if (size > 0) out->append(reinterpret_cast<const char*>(data), size);
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(out->data() + start), static_cast<uInt>(size + 4));
  Put32(out, static_cast<std::uint32_t>(crc));
}

void Be32(unsigned char* p, std::uint32_t v) {
  p[0] = static_cast<unsigned char>(v >> 24);
  p[1] = static_cast<unsigned char>(v >> 16);
  p[2] = static_cast<unsigned char>(v >> 8);
  p[3] = static_cast<unsigned char>(v);
}

// Level 0: the scanlines unfiltered (filter byte 0; nothing to gain from a
// filter when nothing is compressed), 16-bit samples big-endian.
void UnfilteredScanlines(const Image& image, std::size_t row, bool sixteen, std::vector<unsigned char>* raw) {
  const std::size_t h = static_cast<std::size_t>(image.height);
  raw->resize((row + 1) * h);
  for (std::size_t y = 0; y < h; ++y) {
    const unsigned char* src = image.data.data() + y * row;
    unsigned char* dst = raw->data() + y * (row + 1);
    dst[0] = 0;
    if (!sixteen) {
      std::memcpy(dst + 1, src, row);
      continue;
    }
    for (std::size_t i = 0; i < row; i += 2) {
      dst[1 + i] = src[i + 1];
      dst[2 + i] = src[i];
    }
  }
}

// libdeflate's level-0 compressor (stored blocks), one per thread.
libdeflate_compressor* StoredCompressor() {
  thread_local std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> c(
      libdeflate_alloc_compressor(0), libdeflate_free_compressor);
  return c.get();
}

}  // namespace

void FilterPngScanlines(const Image& image, std::vector<unsigned char>* raw) {
  const bool sixteen = image.type == PixelType::kU16;
  const std::size_t bpp = (sixteen ? 2 : 1) * static_cast<std::size_t>(image.channels);
  const std::size_t row = bpp * static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  // Sub (1) for 8-bit samples, Up (2) for 16-bit ones (depth is smooth down
  // a column); 16-bit samples are big-endian (PNG spec 7.2, 9.2).
  thread_local std::vector<unsigned char> line, prev;
  raw->resize((row + 1) * h);
  line.resize(row);
  prev.assign(row, 0);
  for (std::size_t y = 0; y < h; ++y) {
    const unsigned char* src = image.data.data() + y * row;
    unsigned char* dst = raw->data() + y * (row + 1);
    if (sixteen) {
      for (std::size_t i = 0; i < row; i += 2) {
        line[i] = src[i + 1];
        line[i + 1] = src[i];
      }
      dst[0] = 2;
      for (std::size_t i = 0; i < row; ++i) dst[1 + i] = static_cast<unsigned char>(line[i] - prev[i]);
      line.swap(prev);
    } else {
      dst[0] = 1;
      for (std::size_t i = 0; i < bpp; ++i) dst[1 + i] = src[i];
      for (std::size_t i = bpp; i < row; ++i) dst[1 + i] = static_cast<unsigned char>(src[i] - src[i - bpp]);
    }
  }
}

Status EncodePngFast(const Image& image, int zlib_level, std::string* png) {
  if (image.width <= 0 || image.height <= 0 || image.width > (1 << 16) || image.height > (1 << 16) ||
      (image.channels != 1 && image.channels != 3) || image.type == PixelType::kF32) {
    return InvalidArgument("PNG: expected a 1- or 3-channel 8- or 16-bit image");
  }
  const std::size_t bytes_per_sample = image.type == PixelType::kU16 ? 2 : 1;
  const std::size_t bpp = bytes_per_sample * static_cast<std::size_t>(image.channels);
  const std::size_t row = bpp * static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  if (image.data.size() != row * h) return InvalidArgument("PNG: the image buffer does not match its size");
  // One IDAT chunk, whose length is at most 2^31 - 1 (PNG spec 5.3).
  if ((row + 1) * h + (row + 1) * h / 65535 * 5 + 64 > 0x7fffffffu) {
    return InvalidArgument("PNG: the image is too large for this encoder (over 2 GB of scanlines)");
  }

  const bool sixteen = bytes_per_sample == 2;
  std::string& out = *png;
  unsigned char ihdr[13];
  Be32(ihdr, static_cast<std::uint32_t>(image.width));
  Be32(ihdr + 4, static_cast<std::uint32_t>(image.height));
  ihdr[8] = static_cast<unsigned char>(sixteen ? 16 : 8);
  ihdr[9] = image.channels == 3 ? 2 : 0;  // truecolour or greyscale
  ihdr[10] = ihdr[11] = ihdr[12] = 0;     // deflate, adaptive filtering, no interlace
  out.assign("\x89PNG\r\n\x1a\n", 8);
  PutChunk(&out, "IHDR", ihdr, sizeof(ihdr));
  thread_local std::vector<unsigned char> raw, packed;
  std::size_t packed_size = 0;
  if (zlib_level <= 0) {
    UnfilteredScanlines(image, row, sixteen, &raw);
    libdeflate_compressor* stored = StoredCompressor();
    if (stored == nullptr) return IoError("PNG: cannot start libdeflate");
    packed.resize(libdeflate_zlib_compress_bound(stored, raw.size()));
    packed_size = libdeflate_zlib_compress(stored, raw.data(), raw.size(), packed.data(), packed.size());
    if (packed_size == 0) return IoError("PNG: libdeflate compression failed");
  } else if (zlib_level == 1) {
    FilterPngScanlines(image, &raw);
    packed.clear();
    deflate_huffman::Compress(raw.data(), raw.size(), &packed);
    packed_size = packed.size();
  } else {
    FilterPngScanlines(image, &raw);
    z_stream zs{};
    if (deflateInit2(&zs, std::clamp(zlib_level, 0, 9), Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) {
      return IoError("PNG: cannot start zlib");
    }
    packed.resize(deflateBound(&zs, static_cast<uLong>(raw.size())));
    zs.next_in = raw.data();
    zs.avail_in = static_cast<uInt>(raw.size());
    zs.next_out = packed.data();
    zs.avail_out = static_cast<uInt>(packed.size());
    const int rc = deflate(&zs, Z_FINISH);
    packed_size = zs.total_out;
    deflateEnd(&zs);
    if (rc != Z_STREAM_END) return IoError("PNG: zlib compression failed");
  }

  out.reserve(out.size() + packed_size + 64);
  PutChunk(&out, "IDAT", packed.data(), packed_size);
  PutChunk(&out, "IEND", nullptr, 0);
  return Status::Ok();
}

}  // namespace locstudio
