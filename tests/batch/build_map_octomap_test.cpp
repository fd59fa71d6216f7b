// locstudio-batch build-map --octomap: the hybrid map's OctoMap from the
// log's depth images, stored in the .lsmap, exported as .bt, its
// resolution a parameter; left out (and said so) without a camera.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "engine/core/file_util.h"
#include "maps/lsmap_file.h"
#include "maps/octomap_voxels.h"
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

std::string Simulate(const testing::TempDir& dir, const std::string& name, bool camera) {
  const std::string out = dir.File(name);
  const auto r = Batch("simulate " + Preset() + " --set scenario.duration=8 --set camera.rate=3 --set camera.enabled=" +
                       (camera ? "true" : "false") + " --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

TEST(BuildMapOctomap, StoresTheOctomapOfTheDepthImagesAndExportsIt) {
  testing::TempDir dir;
  const std::string log = Simulate(dir, "ft", /*camera=*/true);
  auto r =
      Batch("build-map " + log + " --poses gt --out " + dir.File("map.lsmap") + " --octomap-bt " + dir.File("map.bt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto map = ReadLsmap(dir.File("map.lsmap"));
  ASSERT_TRUE(map.ok()) << map.status().message();
  ASSERT_TRUE(map->octomap_bt.has_value());
  auto voxels = ReadOctomapVoxels(*map->octomap_bt);
  ASSERT_TRUE(voxels.ok()) << voxels.status().ToString();
  EXPECT_GT(voxels->occupied.size(), 1000u);
  EXPECT_DOUBLE_EQ(voxels->resolution_m, 0.05);
  EXPECT_NE(r.output.find("octomap: " + std::to_string(voxels->occupied.size()) + " occupied voxels"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("of the keyframes"), std::string::npos) << r.output;
  auto bt = ReadFileToString(dir.File("map.bt"));
  ASSERT_TRUE(bt.ok()) << bt.status().ToString();
  EXPECT_EQ(*bt, *map->octomap_bt);
  EXPECT_NE(map->provenance.parameters.find("octomap:"), std::string::npos) << map->provenance.parameters;

  // The resolution is a parameter; without keyframes the log's frames are inserted.
  r = Batch("build-map " + log + " --poses gt --keyframes off --set octomap.resolution=0.1 --out " +
            dir.File("coarse.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("camera frames instead"), std::string::npos) << r.output;
  auto coarse = ReadLsmap(dir.File("coarse.lsmap"));
  ASSERT_TRUE(coarse.ok() && coarse->octomap_bt.has_value());
  auto coarse_voxels = ReadOctomapVoxels(*coarse->octomap_bt);
  ASSERT_TRUE(coarse_voxels.ok());
  EXPECT_DOUBLE_EQ(coarse_voxels->resolution_m, 0.1);

  r = Batch("build-map " + log + " --poses gt --octomap off --out " + dir.File("bare.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("octomap: off"), std::string::npos) << r.output;
  auto bare = ReadLsmap(dir.File("bare.lsmap"));
  ASSERT_TRUE(bare.ok());
  EXPECT_FALSE(bare->octomap_bt.has_value());
  EXPECT_FALSE(bare->keyframes.empty());

  r = Batch("build-map " + log + " --poses gt --set octomap.resolution=0 --out " + dir.File("bad.lsmap"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("octomap.resolution"), std::string::npos) << r.output;
}

TEST(BuildMapOctomap, ALogWithoutCameraGetsNoOctomapAndSaysSo) {
  testing::TempDir dir;
  const std::string log = Simulate(dir, "lidar_only", /*camera=*/false);
  auto r = Batch("build-map " + log + " --poses gt --out " + dir.File("map.lsmap"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("octomap: none (the log has no camera)"), std::string::npos) << r.output;
  auto map = ReadLsmap(dir.File("map.lsmap"));
  ASSERT_TRUE(map.ok()) << map.status().message();
  EXPECT_FALSE(map->octomap_bt.has_value());

  r = Batch("build-map " + log + " --poses gt --octomap on --out " + dir.File("on.lsmap"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no camera"), std::string::npos) << r.output;
  r = Batch("build-map " + log + " --poses gt --octomap-bt " + dir.File("m.bt") + " --out " + dir.File("bt.lsmap"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no camera"), std::string::npos) << r.output;
  r = Batch("build-map " + log + " --poses gt --octomap on --out " + dir.File("m.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("need an .lsmap output"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace locstudio
