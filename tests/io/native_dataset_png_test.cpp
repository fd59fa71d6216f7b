// The native dataset writer's PNG encoder: every level gives a file that
// libpng (through OpenCV's decoder, image_io) reads back to the exact
// pixels, including the literal-only Huffman coder of level 1 on the inputs
// that exercise its corners (stored fallback, length-limited codes, one
// distinct byte).

#include "engine/io/native_dataset_png.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/file_util.h"
#include "engine/io/image_io.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

Image MakeImage(int w, int h, int channels, PixelType type) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = channels;
  im.type = type;
  im.data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * im.BytesPerPixel());
  return im;
}

// Encodes at `level`, writes, reads back with ReadImage; returns the file size.
std::size_t ExpectRoundTrip(const Image& image, int level, const std::string& path) {
  std::string png;
  const Status s = EncodePngFast(image, level, &png);
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_TRUE(WriteFileAtomic(path, png).ok());
  auto back = ReadImage(path);
  EXPECT_TRUE(back.ok()) << back.status().ToString();
  if (!back.ok()) return png.size();
  EXPECT_EQ(back->width, image.width);
  EXPECT_EQ(back->height, image.height);
  EXPECT_EQ(back->channels, image.channels);
  EXPECT_EQ(back->type, image.type);
  EXPECT_TRUE(back->data == image.data) << path << " level " << level;
  return png.size();
}

std::uint32_t NextRandom(std::uint64_t* state) {
  *state = *state * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<std::uint32_t>(*state >> 33);
}

TEST(NativeDatasetPng, NoisyColourAndDepthReadBackExactlyAtEveryLevel) {
  testing::TempDir dir;
  // The colour image spans two stored deflate blocks at level 0.
  Image rgb = MakeImage(167, 141, 3, PixelType::kU8);
  Image depth = MakeImage(167, 141, 1, PixelType::kU16);
  std::uint64_t state = 7;
  for (std::size_t i = 0; i < rgb.data.size(); ++i) {
    rgb.data[i] = static_cast<std::uint8_t>(100 + (i % 3) * 40 + NextRandom(&state) % 7);  // noise of a few levels
  }
  auto* z = reinterpret_cast<std::uint16_t*>(depth.data.data());
  for (int i = 0; i < 167 * 141; ++i)
    z[i] = static_cast<std::uint16_t>(i < 100 ? 0 : 9000 + i + NextRandom(&state) % 300);
  for (const int level : {0, 1, 2, 6, 9}) {
    const std::size_t rgb_size = ExpectRoundTrip(rgb, level, dir.File("rgb.png"));
    const std::size_t depth_size = ExpectRoundTrip(depth, level, dir.File("depth.png"));
    if (level == 1) {
      // Literals of a few bits: well under the stored size.
      EXPECT_LT(rgb_size, rgb.data.size() * 2 / 3);
      EXPECT_LT(depth_size, depth.data.size() * 4 / 5);
    }
  }
}

TEST(NativeDatasetPng, IncompressibleBytesAreStoredInSeveralBlocks) {
  // Uniform random bytes: literal coding (level 1) cannot beat 8 bits a
  // byte, so it falls back to stored blocks as level 0 writes them; > 65535
  // bytes need several, split inside rows.
  testing::TempDir dir;
  Image grey = MakeImage(400, 300, 1, PixelType::kU8);
  std::uint64_t state = 3;
  for (auto& b : grey.data) b = static_cast<std::uint8_t>(NextRandom(&state));
  for (const int level : {0, 1}) {
    const std::size_t size = ExpectRoundTrip(grey, level, dir.File("noise.png"));
    EXPECT_LT(size, grey.data.size() + 300 + 100) << level;  // filter bytes, block headers, chunks
  }
}

TEST(NativeDatasetPng, HuffmanLevelLimitsCodesToFifteenBits) {
  // One row whose Sub-filtered bytes have Fibonacci counts (1, 1, 2, 3, 5,
  // ...): an unlimited Huffman code would be 21 bits deep.
  testing::TempDir dir;
  std::vector<std::uint8_t> residuals;
  std::uint64_t a = 1, b = 1;
  for (int symbol = 0; symbol < 22; ++symbol) {
    residuals.insert(residuals.end(), a, static_cast<std::uint8_t>(symbol * 7 + 1));
    const std::uint64_t c = a + b;
    a = b;
    b = c;
  }
  ASSERT_LE(residuals.size(), 65536u);
  Image row = MakeImage(static_cast<int>(residuals.size()), 1, 1, PixelType::kU8);
  std::uint8_t v = 0;
  for (std::size_t i = 0; i < residuals.size(); ++i) row.data[i] = v = static_cast<std::uint8_t>(v + residuals[i]);
  const std::size_t size = ExpectRoundTrip(row, 1, dir.File("fibonacci.png"));
  EXPECT_LT(size, row.data.size() / 2);
}

TEST(NativeDatasetPng, HuffmanLevelCodesFlatAndTinyImages) {
  testing::TempDir dir;
  Image flat = MakeImage(300, 200, 3, PixelType::kU8);
  for (auto& b : flat.data) b = 77;  // Sub filter: all zeros after the first pixel
  EXPECT_LT(ExpectRoundTrip(flat, 1, dir.File("flat.png")), flat.data.size() / 6);
  Image one = MakeImage(1, 1, 1, PixelType::kU16);
  one.data = {0x12, 0x34};
  ExpectRoundTrip(one, 1, dir.File("one.png"));
}

TEST(NativeDatasetPng, RejectsWhatPngCannotHoldHere) {
  std::string png;
  EXPECT_FALSE(EncodePngFast(MakeImage(4, 4, 1, PixelType::kF32), 1, &png).ok());
  EXPECT_FALSE(EncodePngFast(MakeImage(4, 4, 2, PixelType::kU8), 1, &png).ok());
  Image wrong = MakeImage(4, 4, 3, PixelType::kU8);
  wrong.data.pop_back();
  EXPECT_FALSE(EncodePngFast(wrong, 1, &png).ok());
}

}  // namespace
}  // namespace locstudio
