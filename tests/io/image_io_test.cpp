#include "engine/io/image_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

// Independent PNG encodings (written with Python's zlib, not OpenCV): a 2x1
// 8-bit RGB image with pixels (255,0,0) and (0,200,7), and a 2x1 16-bit grey
// image with values 0x0102 and 0xfffe (PNG stores them big-endian).
const unsigned char kRgbPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
    0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00, 0x00, 0x7b, 0x40, 0xe8, 0xdd, 0x00, 0x00, 0x00,
    0x0f, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8, 0xcf, 0xc0, 0xc0, 0x70, 0x82, 0x1d, 0x00, 0x07, 0x98,
    0x01, 0xcf, 0x4b, 0x18, 0xde, 0x9a, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
const unsigned char kDepthPng[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
                                   0x44, 0x52, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x10, 0x00, 0x00, 0x00,
                                   0x00, 0x81, 0xd9, 0xfc, 0x15, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x44, 0x41, 0x54, 0x78,
                                   0x9c, 0x63, 0x60, 0x64, 0xfa, 0xff, 0x0f, 0x00, 0x03, 0x0b, 0x02, 0x01, 0x84, 0x91,
                                   0xe8, 0x13, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

std::string Bytes(const unsigned char* data, std::size_t n) {
  return std::string(reinterpret_cast<const char*>(data), n);
}

std::uint16_t U16At(const Image& image, std::size_t i) {
  std::uint16_t v = 0;
  std::memcpy(&v, image.data.data() + 2 * i, 2);
  return v;
}

Image MakeImage(int w, int h, int channels, PixelType type) {
  Image image;
  image.width = w;
  image.height = h;
  image.channels = channels;
  image.type = type;
  image.data.resize(static_cast<std::size_t>(w * h) * image.BytesPerPixel());
  for (std::size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<std::uint8_t>(i * 37 + 11);
  return image;
}

void ExpectSameImage(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.channels, b.channels);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.data, b.data);
}

TEST(ImageIo, ReadsIndependentRgbPngInRgbOrder) {
  testing::TempDir dir;
  testing::WriteText(dir.File("a.png"), Bytes(kRgbPng, sizeof(kRgbPng)));
  auto image = ReadImage(dir.File("a.png"));
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->width, 2);
  EXPECT_EQ(image->height, 1);
  EXPECT_EQ(image->channels, 3);
  EXPECT_EQ(image->type, PixelType::kU8);
  EXPECT_EQ(image->data, (std::vector<std::uint8_t>{255, 0, 0, 0, 200, 7}));
}

TEST(ImageIo, ReadsIndependent16BitDepthPngAsU16) {
  testing::TempDir dir;
  testing::WriteText(dir.File("d.png"), Bytes(kDepthPng, sizeof(kDepthPng)));
  auto image = ReadImage(dir.File("d.png"));
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->channels, 1);
  EXPECT_EQ(image->type, PixelType::kU16);
  ASSERT_EQ(image->data.size(), 4u);
  EXPECT_EQ(U16At(*image, 0), 0x0102);
  EXPECT_EQ(U16At(*image, 1), 0xfffe);
}

TEST(ImageIo, RgbU8RoundTripIsExact) {
  testing::TempDir dir;
  const Image image = MakeImage(5, 3, 3, PixelType::kU8);
  ASSERT_TRUE(WritePng(dir.File("rgb.png"), image).ok());
  auto back = ReadImage(dir.File("rgb.png"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameImage(image, *back);
}

TEST(ImageIo, GreyU8AndDepthU16RoundTripsAreExact) {
  testing::TempDir dir;
  const Image grey = MakeImage(4, 4, 1, PixelType::kU8);
  Image depth = MakeImage(3, 2, 1, PixelType::kU16);
  const std::uint16_t extremes[2] = {0, 65535};
  std::memcpy(depth.data.data(), extremes, sizeof(extremes));
  ASSERT_TRUE(WritePng(dir.File("grey.png"), grey).ok());
  ASSERT_TRUE(WritePng(dir.File("depth.png"), depth).ok());
  auto g = ReadImage(dir.File("grey.png"));
  auto d = ReadImage(dir.File("depth.png"));
  ASSERT_TRUE(g.ok() && d.ok());
  ExpectSameImage(grey, *g);
  ExpectSameImage(depth, *d);
  EXPECT_EQ(U16At(*d, 1), 65535);
}

TEST(ImageIo, WritePngLeavesOnlyTheTargetFile) {
  testing::TempDir dir;
  ASSERT_TRUE(WritePng(dir.File("x.png"), MakeImage(2, 2, 3, PixelType::kU8)).ok());
  ASSERT_TRUE(WritePng(dir.File("x.png"), MakeImage(3, 1, 3, PixelType::kU8)).ok());  // replaces
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"x.png"});
  EXPECT_EQ(ReadImage(dir.File("x.png"))->width, 3);
}

TEST(ImageIo, WritePngRejectsBadBuffers) {
  testing::TempDir dir;
  Image short_buffer = MakeImage(4, 4, 3, PixelType::kU8);
  short_buffer.data.pop_back();
  EXPECT_EQ(WritePng(dir.File("a.png"), short_buffer).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(WritePng(dir.File("b.png"), Image{}).code(), StatusCode::kInvalidArgument);
  Image two_channels = MakeImage(2, 2, 2, PixelType::kU8);
  EXPECT_EQ(WritePng(dir.File("c.png"), two_channels).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(WritePng(dir.File("d.png"), MakeImage(2, 2, 1, PixelType::kF32)).code(), StatusCode::kUnsupported);
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.png")));
}

TEST(ImageIo, MissingEmptyAndCorruptFilesGiveErrorsNamingTheFile) {
  testing::TempDir dir;
  const std::string missing = dir.File("missing.png");
  auto r = ReadImage(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find(missing), std::string::npos);

  testing::WriteText(dir.File("empty.png"), "");
  testing::WriteText(dir.File("junk.png"), "this is not an image at all");
  testing::WriteText(dir.File("half.png"), Bytes(kRgbPng, sizeof(kRgbPng) / 2));
  // A PNG header that claims 100000 x 100000 pixels must not be decoded.
  std::string huge = Bytes(kRgbPng, sizeof(kRgbPng));
  huge[17] = huge[21] = '\x01';
  huge[18] = huge[22] = '\x86';
  huge[19] = huge[23] = '\xa0';
  testing::WriteText(dir.File("huge.png"), huge);
  for (const char* name : {"empty.png", "junk.png", "half.png", "huge.png"}) {
    auto bad = ReadImage(dir.File(name));
    ASSERT_FALSE(bad.ok()) << name;
    EXPECT_NE(bad.status().message().find(dir.File(name)), std::string::npos) << bad.status().message();
  }
}

TEST(ImageIo, FileLoaderLoadsAFrameOnceOnFirstUse) {
  testing::TempDir dir;
  testing::WriteText(dir.File("a.png"), Bytes(kRgbPng, sizeof(kRgbPng)));
  RgbdFrame frame;
  frame.rgb_path = dir.File("a.png");
  frame.depth_path = dir.File("nope.png");
  frame.SetLoader(MakeFileImageLoader());
  EXPECT_FALSE(frame.HasRgbBuffer());
  auto first = frame.Rgb();
  ASSERT_TRUE(first.ok());
  EXPECT_TRUE(frame.HasRgbBuffer());
  EXPECT_EQ((*first)->data[4], 200);
  EXPECT_EQ(frame.Rgb()->get(), first->get());
  auto depth = frame.Depth();
  ASSERT_FALSE(depth.ok());
  EXPECT_NE(depth.status().message().find("nope.png"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
