#include "engine/io/map_server.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>

#include "engine/core/file_util.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

using namespace std::string_literals;

std::string Yaml(const std::string& image, const std::string& extra = "") {
  return "image: " + image + "\nresolution: 0.1\norigin: [1.5, -2, 0.25]\n" + extra;
}

// The message names `path`; `what` starting with ':' must follow it directly.
::testing::AssertionResult Names(const std::string& msg, const std::string& path, const std::string& what) {
  const bool ok = what[0] == ':' ? msg.find(path + what) != std::string::npos
                                 : msg.find(path) != std::string::npos && msg.find(what) != std::string::npos;
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << msg << "' does not name " << path << " with '" << what << "'";
}

// Cells listed top row first (image order), like the PGM.
std::vector<int> CellsTopDown(const OccupancyGrid& g) {
  std::vector<int> out;
  for (int iy = g.height() - 1; iy >= 0; --iy) {
    for (int ix = 0; ix < g.width(); ++ix) out.push_back(g.At(ix, iy));
  }
  return out;
}

Expected<OccupancyGrid> ReadWith(const testing::TempDir& dir, const std::string& pgm, const std::string& extra_yaml,
                                 MapServerMetadata* md = nullptr) {
  testing::WriteText(dir.File("m.pgm"), pgm);
  testing::WriteText(dir.File("m.yaml"), Yaml("m.pgm", extra_yaml));
  return ReadMapServerMap(dir.File("m.yaml"), md);
}

const std::string kP2 = "P2\n# a comment\n4 2\n255\n0 254 205 206\n89 90 166 255\n";

TEST(MapServerTest, TrinaryThresholdsAndRowOrderAreMapServers) {
  testing::TempDir dir;
  MapServerMetadata md;
  auto g = ReadWith(dir, kP2, "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n", &md);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->width(), 4);
  EXPECT_EQ(g->height(), 2);
  EXPECT_DOUBLE_EQ(g->resolution(), 0.1);
  EXPECT_DOUBLE_EQ(g->origin().x(), 1.5);
  EXPECT_DOUBLE_EQ(g->origin().y(), -2.0);
  EXPECT_DOUBLE_EQ(g->origin().yaw(), 0.25);
  // p = (255 - v) / 255: 205 -> 0.19608 (just above free 0.196: unknown), 206 -> 0.1922 (free),
  // 89 -> 0.651 (occupied), 90 -> 0.647 (unknown).
  EXPECT_EQ(CellsTopDown(*g), (std::vector<int>{100, 0, -1, 0, 100, -1, -1, 0}));
  EXPECT_EQ(g->At(0, 1), 100);  // image row 0 is the top: iy = height - 1
  EXPECT_EQ(md.image, "m.pgm");
  EXPECT_EQ(md.mode, "trinary");
}

TEST(MapServerTest, NegateScaleAndRawModes) {
  testing::TempDir dir;
  auto neg = ReadWith(dir, kP2, "negate: 1\n");
  ASSERT_TRUE(neg.ok()) << neg.status().ToString();
  EXPECT_EQ(CellsTopDown(*neg), (std::vector<int>{0, 100, 100, 100, -1, -1, 100, 100}));  // p = v / 255
  auto scale = ReadWith(dir, kP2, "mode: scale\n");
  ASSERT_TRUE(scale.ok()) << scale.status().ToString();
  // 205: ratio (0.19608 - 0.196) / 0.454 -> 0; 90: 0.99352 -> 99; 166: 0.33705 -> 34.
  EXPECT_EQ(CellsTopDown(*scale), (std::vector<int>{100, 0, 0, 0, 100, 99, 34, 0}));
  auto raw = ReadWith(dir, "P2\n5 1\n255\n0 57 100 101 255\n", "mode: raw\n");
  ASSERT_TRUE(raw.ok()) << raw.status().ToString();
  EXPECT_EQ(CellsTopDown(*raw), (std::vector<int>{0, 57, 100, -1, -1}));
}

TEST(MapServerTest, SixteenBitPgmIsBigEndianAndScaledByMaxval) {
  testing::TempDir dir;
  std::string pgm = "P5\n5 1\n65535\n";
  for (int v : {0, 65535, 50000, 0x00FF, 0xFF00})
    pgm += std::string{static_cast<char>(v >> 8), static_cast<char>(v & 0xFF)};
  auto g = ReadWith(dir, pgm, "");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(CellsTopDown(*g), (std::vector<int>{100, 0, -1, 100, 0}));
}

std::string Be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// A minimal 8-bit PNG (www.w3.org/TR/png): IHDR, one zlib IDAT, IEND.
std::string Png(int w, int h, int color_type, int channels, const std::vector<std::uint8_t>& px) {
  const auto chunk = [](const std::string& type, const std::string& data) {
    const std::string td = type + data;
    return Be32(static_cast<std::uint32_t>(data.size())) + td +
           Be32(static_cast<std::uint32_t>(
               crc32(0, reinterpret_cast<const Bytef*>(td.data()), static_cast<uInt>(td.size()))));
  };
  std::string raw;
  for (int r = 0; r < h; ++r) {
    raw += '\0';  // filter: none
    raw.append(reinterpret_cast<const char*>(px.data()) + r * w * channels, static_cast<std::size_t>(w * channels));
  }
  uLongf n = compressBound(static_cast<uLong>(raw.size()));
  std::string z(n, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(raw.data()),
           static_cast<uLong>(raw.size()));
  z.resize(n);
  const std::string ihdr = Be32(static_cast<std::uint32_t>(w)) + Be32(static_cast<std::uint32_t>(h)) +
                           std::string{8, static_cast<char>(color_type), 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", z) + chunk("IEND", "");
}

TEST(MapServerTest, PngAlphaIsAveragedInTrinaryModeAndMeansUnknownInScaleMode) {
  testing::TempDir dir;
  // Grey + alpha: (g, a) pixels.
  testing::WriteText(dir.File("ga.png"), Png(4, 1, 4, 2, {0, 255, 254, 255, 205, 255, 128, 0}));
  testing::WriteText(dir.File("rgba.png"), Png(2, 1, 6, 4, {255, 0, 0, 255, 10, 20, 30, 0}));
  testing::WriteText(dir.File("ga.yaml"), Yaml("ga.png"));
  testing::WriteText(dir.File("rgba.yaml"), Yaml("rgba.png"));
  testing::WriteText(dir.File("ga_scale.yaml"), Yaml("ga.png", "mode: scale\n"));
  testing::WriteText(dir.File("rgba_scale.yaml"), Yaml("rgba.png", "mode: scale\n"));
  auto ga = ReadMapServerMap(dir.File("ga.yaml"));
  ASSERT_TRUE(ga.ok()) << ga.status().ToString();
  // trinary: mean (3 g + a) / 4 = 63.75 (p 0.75), 254.25 (p 0.003), 217.5 (p 0.147), 96 (p 0.62).
  EXPECT_EQ(CellsTopDown(*ga), (std::vector<int>{100, 0, 0, -1}));
  auto ga_scale = ReadMapServerMap(dir.File("ga_scale.yaml"));
  ASSERT_TRUE(ga_scale.ok());
  // scale: colour mean only; alpha 0 -> unknown.
  EXPECT_EQ(CellsTopDown(*ga_scale), (std::vector<int>{100, 0, 0, -1}));
  auto rgba = ReadMapServerMap(dir.File("rgba.yaml"));
  ASSERT_TRUE(rgba.ok()) << rgba.status().ToString();
  EXPECT_EQ(CellsTopDown(*rgba), (std::vector<int>{-1, 100}));  // (255 + 0 + 0 + 255) / 4 = 127.5; 15 -> p 0.94
  auto rgba_scale = ReadMapServerMap(dir.File("rgba_scale.yaml"));
  ASSERT_TRUE(rgba_scale.ok());
  EXPECT_EQ(CellsTopDown(*rgba_scale), (std::vector<int>{100, -1}));  // mean 85 -> p 0.667
}

TEST(MapServerTest, YamlIsStrictAndErrorsNameFileAndLine) {
  testing::TempDir dir;
  testing::WriteText(dir.File("m.pgm"), kP2);
  const std::string path = dir.File("m.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Yaml("m.pgm", "foo: 1\n"), ":4: unknown key 'foo'"},
      {Yaml("m.pgm", "resolution: 0.2\n"), ":4: duplicate key 'resolution'"},
      {"resolution: 0.1\norigin: [0, 0, 0]\n", ": missing required key 'image'"},
      {"image: m.pgm\norigin: [0, 0, 0]\n", ": missing required key 'resolution'"},
      {"image: m.pgm\nresolution: 0.1\n", ": missing required key 'origin'"},
      {"image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n", ":2: resolution: expected a resolution > 0"},
      {"image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n", ":2: resolution: expected a number, got '.nan'"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n", ":3: origin: expected [x, y, yaw]"},
      {"image: m.pgm\nresolution: 0.1\norigin: [0, x, 0]\n", ":3: origin: expected [x, y, yaw] numbers, got 'x'"},
      {Yaml("m.pgm", "free_thresh: 0.7\n"), ":4: free_thresh (0.7) must be below occupied_thresh (0.65)"},
      {Yaml("m.pgm", "occupied_thresh: 1.5\n"), ":4: occupied_thresh: expected a threshold in [0, 1]"},
      {Yaml("m.pgm", "mode: fancy\n"), ":4: mode: expected trinary, scale or raw, got 'fancy'"},
      {Yaml("m.pgm", "negate: 2\n"), ":4: negate: expected 0 or 1"},
      {"image: [m.pgm\n", "invalid YAML"},
      {"- a\n- b\n", ":1: expected a YAML mapping"},
      {Yaml("missing.pgm"), ":1: image 'missing.pgm': "},
  };
  for (const auto& [text, what] : cases) {
    testing::WriteText(path, text);
    const auto g = ReadMapServerMap(path);
    ASSERT_FALSE(g.ok()) << text;
    EXPECT_TRUE(Names(g.status().message(), path, what));
  }
  // Trailing comments (the MRPT files) and "negate: false" are fine; free_thresh before occupied_thresh too.
  testing::WriteText(path,
                     Yaml("m.pgm", "free_thresh: 0.7\noccupied_thresh: 0.8\nnegate: false\n# trinary counts: x\n"));
  EXPECT_TRUE(ReadMapServerMap(path).ok());
}

TEST(MapServerTest, PgmHeaderIsCheckedRobustly) {
  testing::TempDir dir;
  const std::string path = dir.File("m.pgm");
  MapServerMetadata md;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"P5\n70000 2\n255\n", ":2: PGM: expected width in [1, 65536], got '70000'"},
      {"P5\n60000 60000\n255\n", "60000x60000 is too large for a map"},
      {"P5\n4 2\n255\n\x01\x02\x03\x04\x05", ": PGM: truncated pixel data, expected 8 bytes, got 5"},
      {"P5\n4 2\n0\n", ":3: PGM: expected maxval in [1, 65535], got '0'"},
      {"P5\n4 2\n100\n\x01\x02\x03\x04\x05\x06\x07\xff", ": PGM: pixel 7 is 255, above maxval 100"},
      {"P2\n2 2\n255\n1 2\n3 x\n", ":5: PGM: expected a pixel value in [0, 255], got 'x'"},
      {"P2\n2 2\n255\n1 2\n300 4\n", ":5: PGM: expected a pixel value in [0, 255], got '300'"},
      {"P2\n200 200\n255\n1 2\n", ":4: PGM: truncated pixel data"},
      {"P5\n", ":2: PGM: expected width in [1, 65536], got end of file"},
      {"not an image at all", ": cannot decode image"},
  };
  for (const auto& [bytes, what] : cases) {
    testing::WriteText(path, bytes);
    const auto g = ReadMapImage(path, md);
    ASSERT_FALSE(g.ok()) << bytes;
    EXPECT_TRUE(Names(g.status().message(), path, what));
  }
  testing::WriteText(path, "P5 # comment right after the magic\n# another\n2 # w\n1\n255 \xfe\x00"s);
  auto g = ReadMapImage(path, md);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(CellsTopDown(*g), (std::vector<int>{0, 100}));
  md.resolution_m = 0.0;
  EXPECT_EQ(ReadMapImage(path, md).status().code(), StatusCode::kInvalidArgument);
}

OccupancyGrid RandomGrid(int w, int h, const std::vector<std::int8_t>& values, std::uint32_t seed) {
  OccupancyGrid g(w, h, 0.05, Pose2(1.25, -3.5, 0.3));
  std::mt19937 rng(seed);
  for (auto& c : g.mutable_cells()) c = values[rng() % values.size()];
  return g;
}

TEST(MapServerTest, AwkwardFileNamesRoundTripThroughTheYaml) {
  testing::TempDir dir;
  const OccupancyGrid tri = RandomGrid(5, 4, {-1, 0, 100}, 3);
  for (const std::string& stem :
       std::vector<std::string>{"floor #2", "a: b", "- dash", "Null", "~", "123", "true", " lead", "ünï 東京"}) {
    const std::string path = dir.File(stem + ".yaml");
    ASSERT_TRUE(WriteMapServerMap(path, tri).ok()) << stem;
    MapServerMetadata md;
    auto back = ReadMapServerMap(path, &md);
    ASSERT_TRUE(back.ok()) << stem << ": " << back.status().ToString() << "\n" << ReadFileToString(path).value();
    EXPECT_EQ(md.image, stem + ".pgm");
    EXPECT_TRUE(*back == tri) << stem;
  }
}

TEST(MapServerTest, WriteThenReadGivesTheSameGrid) {
  testing::TempDir dir;
  const std::string path = dir.File("out.yaml");
  const OccupancyGrid tri = RandomGrid(37, 23, {-1, 0, 100}, 7);
  ASSERT_TRUE(WriteMapServerMap(path, tri).ok());
  MapServerMetadata md;
  auto back = ReadMapServerMap(path, &md);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(*back == tri);
  EXPECT_EQ(md.image, "out.pgm");
  // map_saver's greys: occupied 0, free 254, unknown 205.
  std::ifstream in(dir.File("out.pgm"), std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string pgm = ss.str();
  const std::string header = "P5\n# CREATOR: locstudio map_server.cpp 0.05 m/pix\n37 23\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  const auto grey_of = [&](int ix, int iy) {
    return static_cast<unsigned char>(pgm[header.size() + static_cast<std::size_t>((22 - iy) * 37 + ix)]);
  };
  for (int iy = 0; iy < 23; ++iy) {
    for (int ix = 0; ix < 37; ++ix) {
      const int want = tri.At(ix, iy) == 100 ? 0 : tri.At(ix, iy) == 0 ? 254 : 205;
      ASSERT_EQ(grey_of(ix, iy), want);
    }
  }
  // Thresholds under which 205 would read as free (nav2's depot.yaml: free 0.25), and negate.
  for (const auto& [free, negate] : std::vector<std::pair<double, bool>>{{0.25, false}, {0.196, true}, {0.3, true}}) {
    MapServerMetadata m;
    m.free_thresh = free;
    m.negate = negate;
    ASSERT_TRUE(WriteMapServerMap(path, tri, m).ok());
    auto b = ReadMapServerMap(path);
    ASSERT_TRUE(b.ok());
    EXPECT_TRUE(*b == tri) << free << " " << negate;
  }
  // Scale: every value 0..100; raw: every value and unknown.
  std::vector<std::int8_t> all;
  for (int v = 0; v <= 100; ++v) all.push_back(static_cast<std::int8_t>(v));
  for (const char* mode : {"scale", "raw"}) {
    MapServerMetadata m;
    m.mode = mode;
    std::vector<std::int8_t> values = all;
    if (std::string(mode) == "raw") values.push_back(-1);
    OccupancyGrid g(static_cast<int>(values.size()), 1, 0.1, Pose2());
    for (int ix = 0; ix < g.width(); ++ix) g.Set(ix, 0, values[static_cast<std::size_t>(ix)]);
    ASSERT_TRUE(WriteMapServerMap(path, g, m).ok());
    auto b = ReadMapServerMap(path);
    ASSERT_TRUE(b.ok());
    EXPECT_TRUE(*b == g) << mode;
  }
  MapServerMetadata bad;
  bad.free_thresh = 0.9;
  EXPECT_EQ(WriteMapServerMap(path, tri, bad).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(WriteMapServerMap(path, OccupancyGrid(), {}).code(), StatusCode::kInvalidArgument);
}

// ---- real maps -----------------------------------------------------------

struct MapExpect {
  const char* file;
  int width, height;
  double resolution, ox, oy;
  std::size_t occupied, free, unknown;  // counted independently from the PGM with map_server's rule
};

TEST(MapServerTest, EveryRealMapLoadsWithItsSizeOriginAndCellCounts) {
  LS_REQUIRE_DATA("maps/nav2_sim/depot.yaml");
  const MapExpect yamls[] = {
      // depot.yaml has free_thresh 0.25, so its 205 "unknown" greys (p 0.196) read as free.
      {"maps/nav2_sim/depot.yaml", 604, 307, 0.05, 0.0, 0.0, 5947, 179481, 0},
      {"maps/nav2_sim/turtlebot3_world.yaml", 384, 384, 0.05, -10.0, -10.0, 870, 7903, 138683},
      {"maps/nav2_sim/warehouse.yaml", 1006, 1674, 0.03, -15.1, -25.0, 30951, 1422292, 230801},
      // Counts given in the MRPT yaml comments.
      {"mrpt/simul_gt_map.yaml", 1300, 1000, 0.0599999987, -34.0200005, -33.0, 11042, 565340, 723618},
      {"mrpt/localization_demo_map.yaml", 1250, 517, 0.0599999987, -37.9799995, -21.0, 2915, 40235, 603100},
      {"mrpt/simul_gt_map_mrpt_thresh.yaml", 1300, 1000, 0.0599999987, -34.0200005, -33.0, 12058, 579412, 708530},
      {"mrpt/localization_demo_map_mrpt_thresh.yaml", 1250, 517, 0.0599999987, -37.9799995, -21.0, 4153, 61259, 580838},
  };
  for (const MapExpect& e : yamls) {
    MapServerMetadata md;
    auto g = ReadMapServerMap(testing::DataPath(e.file).string(), &md);
    ASSERT_TRUE(g.ok()) << g.status().ToString();
    EXPECT_EQ(g->width(), e.width) << e.file;
    EXPECT_EQ(g->height(), e.height) << e.file;
    EXPECT_EQ(g->resolution(), e.resolution) << e.file;
    EXPECT_EQ(g->origin().x(), e.ox) << e.file;
    EXPECT_EQ(g->origin().y(), e.oy) << e.file;
    EXPECT_EQ(g->origin().yaw(), 0.0) << e.file;
    const auto c = g->Count();
    EXPECT_EQ(c.occupied, e.occupied) << e.file;
    EXPECT_EQ(c.free, e.free) << e.file;
    EXPECT_EQ(c.unknown, e.unknown) << e.file;
    EXPECT_EQ(c.intermediate, 0u) << e.file;
  }
  const MapExpect images[] = {
      {"maps/willow_garage/willow-full.pgm", 584, 526, 0.1, 0, 0, 6961, 134715, 165508},
      {"maps/willow_garage/willow-full-0.05.pgm", 1165, 945, 0.05, 0, 0, 13459, 549308, 538158},
  };
  for (const MapExpect& e : images) {
    MapServerMetadata md;
    md.resolution_m = e.resolution;
    auto g = ReadMapImage(testing::DataPath(e.file).string(), md);
    ASSERT_TRUE(g.ok()) << g.status().ToString();
    EXPECT_EQ(g->width(), e.width);
    EXPECT_EQ(g->height(), e.height);
    EXPECT_EQ(g->resolution(), e.resolution);
    const auto c = g->Count();
    EXPECT_EQ(c.occupied, e.occupied) << e.file;
    EXPECT_EQ(c.free, e.free) << e.file;
    EXPECT_EQ(c.unknown, e.unknown) << e.file;
    std::printf("%-42s %d x %d at %.2f m = %.1f x %.1f m\n", e.file, g->width(), g->height(), g->resolution(),
                g->WidthM(), g->HeightM());
  }
}

// ---- fuzz ------------------------------------------------------------------

// True when `msg` contains "<path>:<digits>: " (a content error with its line).
bool NamesLine(const std::string& msg, const std::string& path) {
  for (std::size_t at = msg.find(path + ":"); at != std::string::npos; at = msg.find(path + ":", at + 1)) {
    std::size_t i = at + path.size() + 1, digits = 0;
    while (i < msg.size() && msg[i] >= '0' && msg[i] <= '9') ++i, ++digits;
    if (digits > 0 && msg.compare(i, 2, ": ") == 0) return true;
  }
  return false;
}

TEST(MapServerTest, MutatedYamlAndImagesGiveAValueOrAnErrorNamingTheFile) {
  testing::TempDir dir;
  const std::string yaml = dir.File("fuzz.yaml");
  const std::string pgm = dir.File("fuzz.pgm");
  const std::string p2 = dir.File("fuzz2.pgm");
  std::string p5 = "P5\n# CREATOR: test\n6 3\n255\n";
  for (int i = 0; i < 18; ++i) p5 += static_cast<char>(i % 3 == 0 ? 0 : i % 3 == 1 ? 254 : 205);
  testing::WriteText(pgm, p5);
  const std::string valid_yaml =
      "image: fuzz.pgm\nmode: trinary\nresolution: 0.05\norigin: [-1.5, 2.25, 0.1]\nnegate: 0\noccupied_thresh: "
      "0.65\nfree_thresh: 0.196\n# comment\n";
  const std::string valid_p2 = "P2\n# comment\n4 2\n255\n0 254 205 206\n89 90 166 255\n";
  int values = 0, errors = 0;
  MapServerMetadata md;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const testing::Mutation& m : testing::Mutate(valid_yaml, seed)) {
      testing::WriteText(yaml, m.text);
      const auto g = ReadMapServerMap(yaml);
      if (g.ok()) {
        ++values;
        continue;
      }
      ++errors;
      const std::string& msg = g.status().message();
      EXPECT_NE(msg.find(yaml), std::string::npos) << m.name << ": " << msg;
      const bool whole_file =
          msg.find("missing required key") != std::string::npos || msg.find("empty map YAML") != std::string::npos;
      if (!whole_file && msg.find("invalid YAML") == std::string::npos) {
        EXPECT_TRUE(NamesLine(msg, yaml)) << m.name << ": " << msg;
      }
    }
    for (const auto& [path, valid] : {std::pair{pgm, p5}, std::pair{p2, valid_p2}}) {
      for (const testing::Mutation& m : testing::Mutate(valid, seed)) {
        testing::WriteText(path, m.text);
        const auto g = ReadMapImage(path, md);
        g.ok() ? ++values : ++errors;
        if (!g.ok()) {
          EXPECT_NE(g.status().message().find(path), std::string::npos) << m.name << ": " << g.status().message();
        }
      }
    }
  }
  EXPECT_GT(values, 0);
  EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace locstudio
