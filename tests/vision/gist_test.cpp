// GIST (engine/vision/gist.h): the 960-value layout, what lights which value,
// invariance to small camera motion, and errors for bad input.
#include "engine/vision/gist.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "tests/vision/gist_images.h"

namespace locstudio {
namespace {

GistExtractor Extractor(const GistConfig& config = {}) {
  Expected<GistExtractor> extractor = GistExtractor::Create(config);
  EXPECT_TRUE(extractor.ok()) << extractor.status().ToString();
  return std::move(extractor.value());
}

GistDescriptor Gist(const GistExtractor& extractor, const Image& image) {
  Expected<GistDescriptor> gist = extractor.Compute(image);
  EXPECT_TRUE(gist.ok()) << gist.status().ToString();
  return gist.ok() ? gist.value() : GistDescriptor{};
}

double Distance(const GistDescriptor& a, const GistDescriptor& b) {
  double sum = 0.0;
  for (int i = 0; i < kGistSize; ++i) {
    const double d = static_cast<double>(a.values[i]) - static_cast<double>(b.values[i]);
    sum += d * d;
  }
  return std::sqrt(sum);
}

double Norm(const GistDescriptor& a) { return Distance(a, GistDescriptor{}); }

TEST(GistTest, LayoutIsChannelFilterTileRowTileCol) {
  EXPECT_EQ(kGistSize, 960);
  EXPECT_EQ(GistValueIndex(0, 0, 0, 0), 0);
  EXPECT_EQ(GistValueIndex(0, 0, 0, 1), 1);
  EXPECT_EQ(GistValueIndex(0, 0, 1, 0), 4);
  EXPECT_EQ(GistValueIndex(0, 1, 0, 0), 16);
  EXPECT_EQ(GistValueIndex(0, GaborBank::FilterIndex(1, 0), 0, 0), 8 * 16);
  EXPECT_EQ(GistValueIndex(0, GaborBank::FilterIndex(2, 3), 3, 3), 319);
  EXPECT_EQ(GistValueIndex(1, 0, 0, 0), 320);
  EXPECT_EQ(GistValueIndex(2, 19, 3, 3), 959);
}

TEST(GistTest, IdenticalImagesGiveDistanceZero) {
  const GistExtractor extractor = Extractor();
  const Image image = testing::SceneImage(640, 480, 1);
  const GistDescriptor a = Gist(extractor, image);
  const GistDescriptor b = Gist(extractor, Image(image));
  EXPECT_EQ(Distance(a, b), 0.0);
  EXPECT_GT(Norm(a), 0.0);
  for (float value : a.values) EXPECT_TRUE(std::isfinite(value) && value >= 0.0f);
}

// A grey image with a grating in one tile at filter f's own frequency and
// orientation: the largest value of the descriptor is that filter in that
// tile (in all three channels alike), for every filter and for every tile.
TEST(GistTest, GratingInOneTileLightsItsFilterAndTileMost) {
  const GistExtractor extractor = Extractor();
  const int size = extractor.config().image_size_px;
  const auto check = [&](int filter_index, int tile_row, int tile_col) {
    const GaborFilter& filter = extractor.bank().filter(filter_index);
    const GistDescriptor gist = Gist(
        extractor, testing::GratingInTile(size, tile_row, tile_col, filter.peak_frequency, filter.orientation_rad));
    const auto red_begin = gist.values.begin();
    const int best = static_cast<int>(std::max_element(red_begin, red_begin + kGistSize / 3) - red_begin);
    SCOPED_TRACE(::testing::Message() << "filter " << filter_index << " tile (" << tile_row << ", " << tile_col << ")");
    EXPECT_EQ(best, GistValueIndex(0, filter_index, tile_row, tile_col));
    for (int c = 1; c < kGistChannels; ++c) {
      EXPECT_FLOAT_EQ(gist.values[GistValueIndex(c, filter_index, tile_row, tile_col)], gist.values[best]);
    }
  };
  for (int f = 0; f < kGistFilters; ++f) check(f, 1, 2);
  for (int row = 0; row < kGistTiles; ++row) {
    for (int col = 0; col < kGistTiles; ++col) check(GaborBank::FilterIndex(1, 3), row, col);
  }
}

// Structure in the red channel only (green and blue flat): the red third of
// the descriptor holds the energy.
TEST(GistTest, ChannelZeroIsRed) {
  Image image = testing::SceneImage(320, 240, 4);
  for (std::size_t i = 0; i < image.data.size(); i += 3) {
    image.data[i + 1] = 90;
    image.data[i + 2] = 90;
  }
  const GistDescriptor gist = Gist(Extractor(), image);
  const auto third = [&](int c) {
    return std::accumulate(gist.values.begin() + c * 320, gist.values.begin() + (c + 1) * 320, 0.0);
  };
  EXPECT_GT(third(0), 100 * third(1));
  EXPECT_GT(third(0), 100 * third(2));
}

// A camera turned by 2 degrees and moved by 8 pixels sees nearly the same
// GIST; another scene a far different one (at the time of writing the ratio
// is 0.10 to 0.20 for these seeds).
TEST(GistTest, SmallRotationAndShiftStayCloserThanAnotherScene) {
  const GistExtractor extractor = Extractor();
  for (std::uint64_t seed : {11, 12, 13, 14}) {
    const Image scene = testing::SceneImage(640, 480, seed);
    const GistDescriptor gist = Gist(extractor, scene);
    const double moved = Distance(gist, Gist(extractor, testing::Warped(scene, 2.0 * M_PI / 180.0, 8.0, -5.0)));
    const double other = Distance(gist, Gist(extractor, testing::SceneImage(640, 480, seed + 100)));
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " moved " << moved << " other " << other);
    EXPECT_LT(moved, 0.35 * other);
  }
}

// The 8 px default padding against the reference's 32 px: the descriptors
// differ by about 2 % of their length (1.5 to 2.2 % for these seeds), far
// less than scenes or a small camera motion do.
TEST(GistTest, DefaultPaddingIsCloseToAWideOne) {
  GistConfig wide;
  wide.boundary_px = 32;
  const GistExtractor narrow_extractor = Extractor();
  const GistExtractor wide_extractor = Extractor(wide);
  for (std::uint64_t seed : {21, 22, 23}) {
    const Image scene = testing::SceneImage(640, 480, seed);
    const GistDescriptor narrow = Gist(narrow_extractor, scene);
    const double difference = Distance(narrow, Gist(wide_extractor, scene)) / Norm(narrow);
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    EXPECT_LT(difference, 0.03);
  }
}

TEST(GistTest, FlatImageGivesTheZeroDescriptor) {
  Image flat;
  flat.width = 64;
  flat.height = 48;
  flat.channels = 3;
  flat.data.assign(64 * 48 * 3, 77);
  const GistDescriptor gist = Gist(Extractor(), flat);
  for (float value : gist.values) EXPECT_EQ(value, 0.0f);
}

TEST(GistTest, BadImagesAreErrors) {
  const GistExtractor extractor = Extractor();
  EXPECT_EQ(extractor.Compute(Image{}).status().code(), StatusCode::kInvalidArgument);

  Image grey;
  grey.width = 32;
  grey.height = 24;
  grey.channels = 1;
  grey.data.assign(32 * 24, 0);
  const Expected<GistDescriptor> from_grey = extractor.Compute(grey);
  EXPECT_EQ(from_grey.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(from_grey.status().message().find("1 channel"), std::string::npos) << from_grey.status().message();

  Image deep = testing::SceneImage(32, 24, 1);
  deep.type = PixelType::kU16;
  EXPECT_EQ(extractor.Compute(deep).status().code(), StatusCode::kInvalidArgument);

  Image short_buffer = testing::SceneImage(32, 24, 1);
  short_buffer.data.resize(100);
  EXPECT_EQ(extractor.Compute(short_buffer).status().code(), StatusCode::kInvalidArgument);
}

TEST(GistTest, BadConfigsNameTheField) {
  GistConfig odd;
  odd.image_size_px = 62;
  const Expected<GistExtractor> from_odd = GistExtractor::Create(odd);
  ASSERT_FALSE(from_odd.ok());
  EXPECT_NE(from_odd.status().message().find("gist.image_size"), std::string::npos) << from_odd.status().message();

  GistConfig tiny;
  tiny.image_size_px = 8;
  const Expected<GistExtractor> from_tiny = GistExtractor::Create(tiny);
  ASSERT_FALSE(from_tiny.ok());
  EXPECT_NE(from_tiny.status().message().find("image_size"), std::string::npos) << from_tiny.status().message();

  GistConfig wide;
  wide.image_size_px = 32;
  wide.boundary_px = 40;
  const Expected<GistExtractor> from_wide = GistExtractor::Create(wide);
  ASSERT_FALSE(from_wide.ok());
  EXPECT_NE(from_wide.status().message().find("gist.boundary"), std::string::npos) << from_wide.status().message();
}

}  // namespace
}  // namespace locstudio
