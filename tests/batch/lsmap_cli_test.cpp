// An .lsmap made by our own build-map from a short simulated run with a
// camera (the fast-textureless loop), then used as a user would: info
// summarizes it, render draws its grid and keyframes, convert exports its
// grid, OctoMap and keyframes and makes one from a map_server map, localize
// runs on it (the same trajectory as on the same grid as a YAML), and a
// project naming it renders its keyframes.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/core/file_util.h"
#include "engine/io/image_io.h"
#include "engine/io/map_server.h"
#include "maps/lsmap_file.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

testing::CommandResult Batch(const std::string& args) {
  return testing::RunCommand(std::string(LOCSTUDIO_BATCH) + " " + args);
}

std::string Preset() {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return std::string(src != nullptr ? src : LOCSTUDIO_SOURCE_ROOT) + "/projects/fast-textureless/scenario.yaml";
}

std::size_t Lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// One log and its map for the whole suite (the simulation and the keyframe
// library are the slow part).
class LsmapCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    auto r = Batch("simulate " + Preset() +
                   " --set scenario.duration=12 --set camera.rate=3 --set camera.enabled=true --out " + Log());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = Batch("build-map " + Log() + " --poses gt --out " + Map());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string File(const std::string& name) { return dir_->File(name); }
  static std::string Log() { return File("ft"); }
  static std::string Map() { return File("map.lsmap"); }
  static testing::TempDir* dir_;
};

testing::TempDir* LsmapCli::dir_ = nullptr;

TEST_F(LsmapCli, InfoSummarizesGridsKeyframesPointsOctomapAnnotationsAndProvenance) {
  auto map = ReadLsmap(Map());
  ASSERT_TRUE(map.ok()) << map.status().message();
  const auto r = Batch("info --json " + Map());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["format"], "lsmap");
  const auto& h = j["hybrid_map"];
  const OccupancyGrid& grid = *map->Grid(kLocalizationGrid);
  EXPECT_EQ(h["grids"]["localization"]["width_cells"], grid.width());
  EXPECT_EQ(h["grids"]["localization"]["cells"], grid.width() * grid.height());
  EXPECT_DOUBLE_EQ(h["grids"]["localization"]["resolution_m"].get<double>(), grid.resolution());
  EXPECT_EQ(h["keyframes"]["count"], map->keyframes.size());
  std::size_t points = 0;
  for (const Keyframe& k : map->keyframes) points += k.PointCount();
  EXPECT_EQ(h["keyframes"]["points_3d"], points);
  EXPECT_EQ(h["octomap"]["bytes"], map->octomap_bt->size());
  EXPECT_EQ(h["annotations"]["gt_points"], 0);
  EXPECT_EQ(h["provenance"]["source_log"], Log());
  EXPECT_GT(map->keyframes.size(), 5u);
  // The OctoMap build-map made from the camera, read back to its voxels.
  ASSERT_TRUE(h["octomap"].is_object()) << h["octomap"].dump();
  EXPECT_GT(h["octomap"]["voxels"].get<long>(), 1000);
  EXPECT_DOUBLE_EQ(h["octomap"]["resolution_m"].get<double>(), 0.05);
  // The text form says the same.
  const auto text = Batch("info " + Map());
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("count: " + std::to_string(map->keyframes.size())), std::string::npos) << text.output;
}

TEST_F(LsmapCli, ConvertExportsTheGridTheKeyframesAndTheOctomap) {
  auto map = ReadLsmap(Map());
  ASSERT_TRUE(map.ok());
  auto r = Batch("convert " + Map() + " " + File("grid.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto grid = ReadMapServerMap(File("grid.yaml"));
  ASSERT_TRUE(grid.ok()) << grid.status().message();
  EXPECT_TRUE(grid->cells() == map->Grid(kLocalizationGrid)->cells());
  EXPECT_NEAR(grid->origin().x(), map->Grid(kLocalizationGrid)->origin().x(), 1e-9);

  // build-map made an OctoMap from the camera: its bytes as stored.
  ASSERT_TRUE(map->octomap_bt.has_value());
  r = Batch("convert " + Map() + " " + File("octo.bt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(*ReadFileToString(File("octo.bt")), *map->octomap_bt);
  // Without one: an error naming the file, nothing written.
  HybridMap without_octomap = *map;
  without_octomap.octomap_bt.reset();
  ASSERT_TRUE(WriteLsmap(File("no-octo.lsmap"), without_octomap).ok());
  r = Batch("convert " + File("no-octo.lsmap") + " " + File("none.bt"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(File("no-octo.lsmap") + ": the map has no OctoMap"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(File("none.bt")));

  r = Batch("convert " + Map() + " " + File("keyframes"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path kf(File("keyframes"));
  std::size_t rgb = 0, depth = 0, keypoints = 0, points = 0;
  for (const auto& e : fs::directory_iterator(kf / "rgb")) rgb += e.path().extension() == ".png";
  for (const auto& e : fs::directory_iterator(kf / "depth")) depth += e.path().extension() == ".png";
  for (const Keyframe& k : map->keyframes) {
    keypoints += k.keypoints.size();
    points += k.PointCount();
  }
  EXPECT_EQ(rgb, map->keyframes.size());
  EXPECT_EQ(depth, map->keyframes.size());
  const Keyframe& first = map->keyframes.front();
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(first.id));
  EXPECT_EQ(*ReadFileToString((kf / "rgb" / name).string()), first.rgb_png);
  EXPECT_EQ(Lines((kf / "poses.tum").string()), map->keyframes.size() + 1);  // + the header
  EXPECT_EQ(Lines((kf / "gist.csv").string()), map->keyframes.size() + 1);
  EXPECT_EQ(Lines((kf / "cameras.csv").string()), map->keyframes.size() + 1);
  EXPECT_EQ(Lines((kf / "orb.csv").string()), keypoints + 1);
  // A row per keypoint; those without a 3-D point end in three empty fields.
  std::ifstream orb((kf / "orb.csv").string());
  std::string line;
  std::getline(orb, line);
  std::size_t with_point = 0;
  while (std::getline(orb, line)) with_point += line.size() < 3 || line.compare(line.size() - 3, 3, ",,,") != 0;
  EXPECT_EQ(with_point, points);
  std::ifstream gist((kf / "gist.csv").string());
  std::getline(gist, line);
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), static_cast<long>(kKeyframeGistSize) + 1);
  EXPECT_FALSE(fs::exists(File("keyframes.tmp")));

  // And a map_server map back into an .lsmap.
  r = Batch("convert " + File("grid.yaml") + " " + File("back.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto back = ReadLsmap(File("back.lsmap"));
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(back->Grid(kLocalizationGrid)->cells() == grid->cells());
  EXPECT_TRUE(back->keyframes.empty());
  EXPECT_NE(back->provenance.parameters.find("grid.yaml"), std::string::npos);
}

TEST_F(LsmapCli, AnUnreadableLsmapIsAnErrorNamingIt) {
  testing::WriteText(File("bad.lsmap"), "image: map.pgm\n");
  for (const std::string& args :
       {"info " + File("bad.lsmap"), "convert " + File("bad.lsmap") + " " + File("x.yaml"),
        "render " + File("bad.lsmap") + " --out " + File("x.png"),
        "localize " + Log() + " --pipeline amcl --map " + File("bad.lsmap") + " --out " + File("x")}) {
    const auto r = Batch(args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find(File("bad.lsmap")), std::string::npos) << args << ": " << r.output;
  }
}

// Pixels that differ between two renders of the same size.
std::size_t DifferentPixels(const std::string& a, const std::string& b) {
  auto ia = ReadImage(a), ib = ReadImage(b);
  EXPECT_TRUE(ia.ok() && ib.ok());
  if (!ia.ok() || !ib.ok() || ia->data.size() != ib->data.size()) return 0;
  std::size_t n = 0;
  const int c = ia->channels;
  for (std::size_t i = 0; i + c <= ia->data.size(); i += c) {
    n += !std::equal(ia->data.begin() + i, ia->data.begin() + i + c, ib->data.begin() + i);
  }
  return n;
}

TEST_F(LsmapCli, RenderDrawsTheGridAndTheKeyframes) {
  auto r = Batch("render " + Map() + " --size 640x400 --out " + File("with.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Batch("render " + Map() + " --size 640x400 --layers grid --out " + File("without.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Each keyframe's glyph (and the legend) covers pixels of its own.
  EXPECT_GT(DifferentPixels(File("with.png"), File("without.png")), 300u);
}

TEST_F(LsmapCli, LocalizeOnTheLsmapIsLocalizeOnItsGrid) {
  ASSERT_EQ(Batch("convert " + Map() + " " + File("loc_grid.yaml")).exit_code, 0);
  auto r = Batch("localize " + Log() + " --pipeline amcl --map " + Map() + " --out " + File("on_lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Batch("localize " + Log() + " --pipeline amcl --map " + File("loc_grid.yaml") + " --out " + File("on_yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(*ReadFileToString(File("on_lsmap/trajectory.tum")), *ReadFileToString(File("on_yaml/trajectory.tum")));
  auto metrics = ReadFileToString(File("on_lsmap/metrics.json"));
  ASSERT_TRUE(metrics.ok());
  const double rmse = nlohmann::json::parse(*metrics)["ate"]["rmse_m"].get<double>();
  EXPECT_LT(rmse, 0.1);
  const auto run = nlohmann::json::parse(*ReadFileToString(File("on_lsmap/run.json")));
  EXPECT_EQ(run["map"], Map());
}

// A project naming the .lsmap: its render (and so the report's map.png) shows the keyframes.
TEST_F(LsmapCli, AProjectOnTheLsmapRendersItsKeyframes) {
  const std::string project = File("project.yaml");
  testing::WriteText(project,
                     "name: ft-lsmap\ninput: {log: ft}\nmap: {file: map.lsmap}\n"
                     "pipelines:\n  - {name: amcl, pipeline: amcl}\n");
  auto r = Batch("render " + project + " --size 640x400 --layers grid,keyframes --out " + File("p_with.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Batch("render " + project + " --size 640x400 --layers grid --out " + File("p_without.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(DifferentPixels(File("p_with.png"), File("p_without.png")), 300u);
}

// Its report: the map with the keyframes, and the OctoMap in 3-D (octomap.png, in the page).
TEST_F(LsmapCli, TheReportOfAProjectOnTheLsmapShowsItsOctomap) {
  const std::string project = File("report-project.yaml");
  testing::WriteText(project,
                     "name: ft-lsmap\ninput: {log: ft}\nmap: {file: map.lsmap}\n"
                     "pipelines:\n  - {name: amcl, pipeline: amcl, params: {amcl: {max_particles: 300}}}\n");
  const auto r = Batch("report " + project + " --out " + File("report"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path octo = fs::path(File("report")) / "octomap.png";
  ASSERT_TRUE(fs::exists(octo)) << r.output;
  EXPECT_GT(fs::file_size(octo), 10000u);
  const auto html = ReadFileToString(File("report") + "/index.html");
  ASSERT_TRUE(html.ok());
  EXPECT_NE(html->find("occupied voxels"), std::string::npos);
  EXPECT_NE(html->find("keyframes (orange camera glyphs"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
