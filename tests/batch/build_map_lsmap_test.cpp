// locstudio-batch build-map --out MAP.lsmap, driven as a user would: the
// hybrid map's grid is the one --out MAP.yaml writes for the same log and
// poses, the keyframe library comes from the log's camera (or is left out,
// and the command says why), and the provenance names the log.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/core/sha256.h"
#include "engine/io/map_server.h"
#include "maps/lsmap_file.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

testing::CommandResult Batch(const std::string& args) {
  return testing::RunCommand(std::string(LOCSTUDIO_BATCH) + " " + args);
}

std::string Preset() {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/projects/fast-textureless/scenario.yaml";
}

// A short simulated run of the fast-textureless loop, camera at 3 Hz (or off).
std::string Simulate(const testing::TempDir& dir, const std::string& name, bool camera) {
  const std::string out = dir.File(name);
  const auto r =
      Batch("simulate " + Preset() + " --set scenario.duration=12 --set camera.rate=3 --set camera.enabled=" +
            (camera ? "true" : "false") + " --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

TEST(BuildMapLsmap, WritesTheYamlGridAndTheKeyframesOfTheCamera) {
  testing::TempDir dir;
  const std::string log = Simulate(dir, "ft", /*camera=*/true);
  auto r = Batch("build-map " + log + " --poses gt --out " + dir.File("map.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Batch("build-map " + log + " --poses gt --out " + dir.File("map.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("keyframes: "), std::string::npos) << r.output;

  auto yaml_grid = ReadMapServerMap(dir.File("map.yaml"));
  ASSERT_TRUE(yaml_grid.ok()) << yaml_grid.status().message();
  auto map = ReadLsmap(dir.File("map.lsmap"));
  ASSERT_TRUE(map.ok()) << map.status().message();
  const OccupancyGrid* grid = map->Grid(kLocalizationGrid);
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->width(), yaml_grid->width());
  EXPECT_EQ(grid->height(), yaml_grid->height());
  EXPECT_DOUBLE_EQ(grid->resolution(), yaml_grid->resolution());
  EXPECT_NEAR(grid->origin().x(), yaml_grid->origin().x(), 1e-9);
  EXPECT_NEAR(grid->origin().y(), yaml_grid->origin().y(), 1e-9);
  EXPECT_TRUE(grid->cells() == yaml_grid->cells());

  EXPECT_GT(map->keyframes.size(), 0u);
  EXPECT_NE(r.output.find("keyframes: " + std::to_string(map->keyframes.size()) + " of "), std::string::npos)
      << r.output;
  for (const Keyframe& k : map->keyframes) EXPECT_EQ(k.gist.size(), kKeyframeGistSize);

  const MapProvenance& p = map->provenance;
  EXPECT_EQ(p.source_log_path, log);
  auto sha = Sha256OfPath(log);
  ASSERT_TRUE(sha.ok());
  EXPECT_EQ(p.source_log_sha256, *sha);
  EXPECT_NE(p.parameters.find("min_distance"), std::string::npos) << p.parameters;
  EXPECT_NE(p.parameters.find("resolution"), std::string::npos) << p.parameters;
  const auto version = Batch("--version");
  EXPECT_NE(version.output.find(p.program_version), std::string::npos) << p.program_version;
  EXPECT_FALSE(p.program_version.empty());

  r = Batch("build-map " + log + " --poses gt --keyframes off --out " + dir.File("bare.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto bare = ReadLsmap(dir.File("bare.lsmap"));
  ASSERT_TRUE(bare.ok()) << bare.status().message();
  EXPECT_TRUE(bare->keyframes.empty());
  EXPECT_TRUE(bare->grids.at(kLocalizationGrid) == *grid);
}

TEST(BuildMapLsmap, ALogWithoutCameraGetsNoKeyframesAndSaysSo) {
  testing::TempDir dir;
  const std::string log = Simulate(dir, "lidar_only", /*camera=*/false);
  auto r = Batch("build-map " + log + " --poses gt --out " + dir.File("map.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no camera"), std::string::npos) << r.output;
  auto map = ReadLsmap(dir.File("map.lsmap"));
  ASSERT_TRUE(map.ok()) << map.status().message();
  EXPECT_TRUE(map->keyframes.empty());
  EXPECT_NE(map->Grid(kLocalizationGrid), nullptr);

  r = Batch("build-map " + log + " --poses gt --keyframes on --out " + dir.File("on.lsmap"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no camera"), std::string::npos) << r.output;
  r = Batch("build-map " + log + " --poses gt --keyframes on --out " + dir.File("m.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// --poses slam: the poses come from the scans and the raw odometry; the
// trajectory is written beside the map and kept in the .lsmap provenance
// with the slam parameters.
TEST(BuildMapLsmap, SlamPosesAreWrittenBesideTheMapAndIntoItsProvenance) {
  testing::TempDir dir;
  const std::string log = Simulate(dir, "slam", /*camera=*/false);
  auto r = Batch("build-map " + log + " --poses slam --set slam.loop.min_node_gap=10 --out " + dir.File("map.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("slam: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("loop closures"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("real time"), std::string::npos) << r.output;
  std::ifstream in(dir.File("map.slam.tum"));
  ASSERT_TRUE(in.good()) << "no map.slam.tum beside map.lsmap";
  std::stringstream tum;
  tum << in.rdbuf();
  EXPECT_GT(tum.str().size(), 100u);
  auto map = ReadLsmap(dir.File("map.lsmap"));
  ASSERT_TRUE(map.ok()) << map.status().message();
  EXPECT_EQ(map->provenance.slam_trajectory_tum, tum.str());
  EXPECT_NE(map->provenance.parameters.find("poses: slam"), std::string::npos);
  EXPECT_NE(map->provenance.parameters.find("optimize_every"), std::string::npos) << map->provenance.parameters;

  // A map_server output gets its MAP.slam.tum too; gt poses record no slam section.
  r = Batch("build-map " + log + " --poses slam --out " + dir.File("grid.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::ifstream(dir.File("grid.slam.tum")).good());
  r = Batch("build-map " + log + " --poses gt --keyframes off --out " + dir.File("gt.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto gt = ReadLsmap(dir.File("gt.lsmap"));
  ASSERT_TRUE(gt.ok()) << gt.status().message();
  EXPECT_TRUE(gt->provenance.slam_trajectory_tum.empty());
  EXPECT_EQ(gt->provenance.parameters.find("optimize_every"), std::string::npos);
  r = Batch("build-map " + log + " --poses slam --set slam.loop.min_score=2 --out " + dir.File("bad.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("slam.loop.min_score"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace locstudio
