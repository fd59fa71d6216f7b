#include "engine/io/native_dataset_png.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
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
// filter when nothing is compressed) in stored deflate blocks of at most
// 65535 bytes (RFC 1951, 3.2.4), written straight into the IDAT chunk: one
// copy of the pixels plus the Adler-32 and CRC-32 passes.
void PutStoredIdat(const Image& image, std::size_t row, bool sixteen, std::string* out) {
  const std::size_t h = static_cast<std::size_t>(image.height);
  const std::size_t raw = (row + 1) * h;
  const std::size_t blocks = (raw + 65534) / 65535;
  const std::size_t data_size = 2 + blocks * 5 + raw + 4;
  const std::size_t chunk = out->size();
  out->resize(chunk + 8 + data_size + 4);
  auto* const base = reinterpret_cast<unsigned char*>(out->data()) + chunk;
  Be32(base, static_cast<std::uint32_t>(data_size));
  std::memcpy(base + 4, "IDAT", 4);
  unsigned char* dst = base + 8;
  *dst++ = 0x78;  // zlib header: deflate, 32 K window, fastest; (0x78 * 256 + 0x01) % 31 == 0
  *dst++ = 0x01;
  std::size_t left_in_block = 0, left = raw;
  uLong adler = adler32(0L, Z_NULL, 0);
  thread_local std::vector<unsigned char> line;
  line.resize(row + 1);
  line[0] = 0;
  for (std::size_t y = 0; y < h; ++y) {
    const unsigned char* src = image.data.data() + y * row;
    if (sixteen) {
      for (std::size_t i = 0; i < row; i += 2) {  // big-endian samples
        line[1 + i] = src[i + 1];
        line[2 + i] = src[i];
      }
    } else {
      std::memcpy(line.data() + 1, src, row);
    }
    adler = adler32(adler, line.data(), static_cast<uInt>(row + 1));
    for (std::size_t pos = 0; pos < row + 1;) {
      if (left_in_block == 0) {
        left_in_block = std::min<std::size_t>(65535, left);
        *dst++ = left_in_block == left ? 1 : 0;  // BFINAL on the last block; BTYPE 00
        dst[0] = static_cast<unsigned char>(left_in_block);
        dst[1] = static_cast<unsigned char>(left_in_block >> 8);
        dst[2] = static_cast<unsigned char>(~left_in_block);
        dst[3] = static_cast<unsigned char>(~left_in_block >> 8);
        dst += 4;
      }
      const std::size_t n = std::min(left_in_block, row + 1 - pos);
      std::memcpy(dst, line.data() + pos, n);
      dst += n;
      pos += n;
      left_in_block -= n;
      left -= n;
    }
  }
  Be32(dst, static_cast<std::uint32_t>(adler));
  dst += 4;
  const uLong crc = crc32(0L, base + 4, static_cast<uInt>(4 + data_size));
  Be32(dst, static_cast<std::uint32_t>(crc));
}

}  // namespace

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
  if (zlib_level <= 0) {
    PutStoredIdat(image, row, sixteen, &out);
    PutChunk(&out, "IEND", nullptr, 0);
    return Status::Ok();
  }

  // Filtered scanlines: Sub (1) for 8-bit samples, Up (2) for 16-bit ones
  // (depth is smooth down a column); 16-bit samples are big-endian.
  thread_local std::vector<unsigned char> raw, line, prev, packed;
  raw.resize((row + 1) * h);
  line.resize(row);
  prev.assign(row, 0);
  for (std::size_t y = 0; y < h; ++y) {
    const unsigned char* src = image.data.data() + y * row;
    unsigned char* dst = raw.data() + y * (row + 1);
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

  std::size_t packed_size = 0;
  if (zlib_level == 1) {
    packed.clear();
    deflate_huffman::Compress(raw.data(), raw.size(), &packed);
    packed_size = packed.size();
  } else {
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
