#include "maps/lsmap_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/maps/lsmap_test_maps.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

TEST(LsmapFile, RoundTripKeepsEveryFieldOfEveryPart) {
  testing::TempDir dir;
  const HybridMap map = testing::SyntheticHybridMap(7, 50);
  const std::string path = dir.File("map.lsmap");
  ASSERT_TRUE(WriteLsmap(path, map).ok());
  const Expected<HybridMap> read = ReadLsmap(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_TRUE(testing::SameMap(map, *read));
}

// SQLite keeps a REAL -0.0 as 0.0; a planar pose's quaternion often has
// a -0.0 component (yaw around pi, a heading of -0.0), and the row's CRC
// must still match what is read back.
TEST(LsmapFile, NegativeZeroInAPoseReadsBackAsZero) {
  testing::TempDir dir;
  HybridMap map = testing::SyntheticHybridMap(7, 3);
  map.keyframes[1].T_map_base = Pose3(Eigen::Quaterniond(1.0, -0.0, 0.0, -0.0), Eigen::Vector3d(-0.0, 1.0, 0.0));
  const std::string path = dir.File("map.lsmap");
  ASSERT_TRUE(WriteLsmap(path, map).ok());
  const Expected<HybridMap> read = ReadLsmap(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_TRUE(testing::SameMap(map, *read));  // -0.0 == 0.0
}

TEST(LsmapFile, TheSyntheticMapHasWhatTheRoundTripClaimsToCover) {
  const HybridMap map = testing::SyntheticHybridMap(7, 50);
  std::size_t with = 0, without = 0;
  for (const Keyframe& k : map.keyframes) {
    with += k.PointCount();
    without += k.keypoints.size() - k.PointCount();
  }
  EXPECT_GT(with, 0u);
  EXPECT_GT(without, 0u);
  EXPECT_EQ(map.grids.size(), 2u);
  EXPECT_TRUE(map.octomap_bt.has_value());
  EXPECT_TRUE(map.annotations.mask.has_value());
}

TEST(LsmapFile, AMapWithoutOptionalPartsReadsBackWithoutThem) {
  testing::TempDir dir;
  HybridMap map;
  map.grids[kLocalizationGrid] = OccupancyGrid(4, 3, 0.1, Pose2(), OccupancyGrid::kFree);
  ASSERT_TRUE(WriteLsmap(dir.File("m.lsmap"), map).ok());
  const Expected<HybridMap> read = ReadLsmap(dir.File("m.lsmap"));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_TRUE(testing::SameMap(map, *read));
  EXPECT_FALSE(read->octomap_bt.has_value());
  EXPECT_FALSE(read->annotations.mask.has_value());
}

TEST(LsmapFile, InfoCountsWhatTheMapHolds) {
  testing::TempDir dir;
  const HybridMap map = testing::SyntheticHybridMap(11, 20);
  ASSERT_TRUE(WriteLsmap(dir.File("map.lsmap"), map).ok());
  const Expected<LsmapInfo> info = ReadLsmapInfo(dir.File("map.lsmap"));
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  std::size_t keypoints = 0, points = 0, image_bytes = 0;
  for (const Keyframe& k : map.keyframes) {
    keypoints += k.keypoints.size();
    points += k.PointCount();
    image_bytes += k.rgb_png.size() + k.depth_png.size();
  }
  EXPECT_EQ(info->schema_version, kLsmapSchemaVersion);
  EXPECT_FALSE(info->writer_version.empty());
  EXPECT_EQ(info->created_utc.size(), 20u);  // 2026-12-24T03:50:00Z
  ASSERT_EQ(info->grids.size(), 2u);
  EXPECT_EQ(info->grids[0].name, kCostGrid);
  EXPECT_EQ(info->grids[1].name, kLocalizationGrid);
  EXPECT_EQ(info->grids[1].width, 120);
  EXPECT_EQ(info->grids[1].height, 80);
  EXPECT_EQ(info->keyframes, 20u);
  EXPECT_EQ(info->keypoints, keypoints);
  EXPECT_EQ(info->keypoint_points, points);
  EXPECT_EQ(info->image_bytes, image_bytes);
  EXPECT_EQ(info->gt_points, 5u);
  EXPECT_EQ(info->regions, 2u);
  EXPECT_TRUE(info->has_mask);
  EXPECT_TRUE(info->has_octomap);
  EXPECT_EQ(info->octomap_bytes, map.octomap_bt->size());
  EXPECT_TRUE(info->provenance == map.provenance);
}

TEST(LsmapFile, SavingOverAnOlderMapReplacesItAndLeavesNoTemporary) {
  testing::TempDir dir;
  const std::string path = dir.File("map.lsmap");
  ASSERT_TRUE(WriteLsmap(path, testing::SyntheticHybridMap(1, 3)).ok());
  const HybridMap newer = testing::SyntheticHybridMap(2, 5);
  ASSERT_TRUE(WriteLsmap(path, newer).ok());
  const Expected<HybridMap> read = ReadLsmap(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_TRUE(testing::SameMap(newer, *read));
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"map.lsmap"});
}

TEST(LsmapFile, AnInvalidMapIsRefusedBeforeAnythingIsWritten) {
  testing::TempDir dir;
  const std::string path = dir.File("map.lsmap");
  HybridMap no_grid = testing::SyntheticHybridMap(3, 2);
  no_grid.grids.erase(kLocalizationGrid);
  HybridMap short_gist = testing::SyntheticHybridMap(3, 2);
  short_gist.keyframes[1].gist.resize(100);
  HybridMap twice = testing::SyntheticHybridMap(3, 2);
  twice.keyframes[1].id = twice.keyframes[0].id;
  HybridMap few_points = testing::SyntheticHybridMap(3, 2);
  few_points.keyframes[0].keypoints.emplace_back();
  for (const HybridMap* m : {&no_grid, &short_gist, &twice, &few_points}) {
    const Status s = WriteLsmap(path, *m);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.ToString();
    EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  }
  EXPECT_NE(WriteLsmap(path, short_gist).message().find("keyframe 103: gist has 100 values, expected 960"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(LsmapFile, KeyframeImagesDecodeToWhatWasEncoded) {
  Image rgb;
  rgb.width = 5;
  rgb.height = 4;
  rgb.channels = 3;
  for (int i = 0; i < 60; ++i) rgb.data.push_back(static_cast<std::uint8_t>(i * 4));
  Image depth;
  depth.width = 5;
  depth.height = 4;
  depth.channels = 1;
  depth.type = PixelType::kU16;
  for (int i = 0; i < 20; ++i) {
    const std::uint16_t v = static_cast<std::uint16_t>(1000 + 997 * i);  // above 255: both bytes matter
    depth.data.push_back(static_cast<std::uint8_t>(v & 0xff));
    depth.data.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  Keyframe k;
  k.rgb_png = EncodePng(rgb).value();
  k.depth_png = EncodePng(depth).value();
  const Expected<Image> rgb_back = DecodeRgb(k);
  const Expected<Image> depth_back = DecodeDepth(k);
  ASSERT_TRUE(rgb_back.ok()) << rgb_back.status().ToString();
  ASSERT_TRUE(depth_back.ok()) << depth_back.status().ToString();
  EXPECT_EQ(rgb_back->data, rgb.data);
  EXPECT_EQ(rgb_back->channels, 3);
  EXPECT_EQ(depth_back->data, depth.data);
  EXPECT_EQ(depth_back->type, PixelType::kU16);
  // Swapped: the depth helper refuses a colour image, naming the keyframe.
  std::swap(k.rgb_png, k.depth_png);
  EXPECT_NE(DecodeDepth(k).status().message().find("keyframe 0: depth"), std::string::npos);
}

TEST(LsmapFile, SlamTrajectoryInTheProvenanceRoundTripsAndIsEmptyWithout) {
  testing::TempDir dir;
  const std::string with = dir.File("slam.lsmap");
  HybridMap map = testing::SyntheticHybridMap(4, 2);
  map.provenance.slam_trajectory_tum = "1.000000000 0.5 -0.25 0 0 0 0.0998 0.995\n2.000000000 1 0 0 0 0 0 1\n";
  ASSERT_TRUE(WriteLsmap(with, map).ok());
  const Expected<HybridMap> read = ReadLsmap(with);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->provenance.slam_trajectory_tum, map.provenance.slam_trajectory_tum);
  const Expected<LsmapInfo> info = ReadLsmapInfo(with);
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  EXPECT_TRUE(info->provenance == map.provenance);
  // A map written without one (as every file before the field) reads as empty.
  const std::string without = dir.File("plain.lsmap");
  ASSERT_TRUE(WriteLsmap(without, testing::SyntheticHybridMap(4, 2)).ok());
  const Expected<HybridMap> plain = ReadLsmap(without);
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  EXPECT_TRUE(plain->provenance.slam_trajectory_tum.empty());
}

}  // namespace
}  // namespace locstudio
