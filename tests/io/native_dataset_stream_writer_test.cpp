// NativeDatasetStreamWriter: events appended one at a time give the folder
// WriteNativeDataset writes for the whole log, byte for byte, also over an
// existing dataset; a failed write leaves the existing one as it was.

#include "engine/io/native_dataset_stream_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "engine/core/file_util.h"
#include "engine/io/image_io.h"
#include "engine/io/native_dataset.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

Image PatternImage(int w, int h, int channels, PixelType type, int seed) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = channels;
  im.type = type;
  im.data.resize(static_cast<std::size_t>(w * h) * im.BytesPerPixel());
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(i * 17 + seed);
  return im;
}

LaserScan Scan(const std::string& sensor, Timestamp stamp, std::vector<float> ranges) {
  LaserScan s;
  s.sensor = sensor;
  s.stamp = stamp;
  s.T_base_laser = sensor == "front" ? Pose2(0.2, 0.0, 0.0) : Pose2(-0.2, 0.0, M_PI);
  s.angle_min_rad = -1.5f;
  s.angle_increment_rad = 0.1f + 0.2f;
  s.range_min_m = 0.05f;
  s.range_max_m = 30.0f;
  s.ranges_m = std::move(ranges);
  return s;
}

// Two lasers whose later scans are longer than their first (the header
// names the longest), an odometry event before a scan of the same stamp
// (event_order.csv needed), frames in memory, two at one stamp, and one by
// path.
SensorLog AwkwardLog(const fs::path& image_dir) {
  SensorLog log;
  log.name = "stream";
  log.params = {{"robot", "pioneer"}, {"number", "0.30000000000000004"}};
  log.has_camera = true;
  log.camera.fx = 517.3;
  log.camera.width = 4;
  log.camera.height = 3;
  log.extrinsics = {{"camera", Pose3()}};
  log.Add(Scan("front", 1000, {1.0f, 2.0f}));
  log.Add(Scan("rear", 1000, {}));
  Odometry o;
  o.stamp = 2000;
  o.T_odom_base = Pose2(0.1 + 0.2, -1e-300, 0.5);
  o.v_mps = 0.25;
  log.Add(o);
  log.Add(Scan("front", 2000, {1.0f, std::numeric_limits<float>::infinity(), 3.0f, 4.0f, 5.5f}));
  log.Add(Scan("rear", 2500, {7.0f, 8.0f, 9.0f}));
  Imu imu;
  imu.stamp = 2500;
  imu.gyro_rps = Eigen::Vector3d(0.1, -0.2, 0.3);
  imu.accel_mps2 = Eigen::Vector3d(0.0, 9.81, 0.1 + 0.2);
  log.Add(imu);
  RgbdFrame a;
  a.stamp = a.depth_stamp = 3000;
  a.SetRgb(PatternImage(4, 3, 3, PixelType::kU8, 1));
  a.SetDepth(PatternImage(4, 3, 1, PixelType::kU16, 2));
  log.Add(a);
  RgbdFrame b;  // the same stamp: the next file names
  b.stamp = b.depth_stamp = 3000;
  b.SetRgb(PatternImage(4, 3, 3, PixelType::kU8, 3));
  log.Add(b);
  RgbdFrame files;
  files.stamp = 3500;
  files.depth_stamp = 3501;
  EXPECT_TRUE(WritePng((image_dir / "c.png").string(), PatternImage(4, 3, 3, PixelType::kU8, 4)).ok());
  files.rgb_path = (image_dir / "c.png").string();
  files.SetLoader(MakeFileImageLoader());
  log.Add(files);
  GroundTruthPose gt;
  gt.stamp = 4000;
  gt.T_world_base = Pose3(Eigen::Quaterniond(0.3, -0.1, 0.2, 0.9), Eigen::Vector3d(0.1 + 0.2, 1.0, 0.0));
  log.Add(gt);
  return log;
}

// Laser, odometry, IMU and ground truth in the default merge order.
SensorLog PlainLog() {
  SensorLog log;
  log.name = "plain";
  for (Timestamp t = 0; t < 5; ++t) {
    log.Add(Scan("front", t * 100, {1.0f + static_cast<float>(t), 2.0f}));
    Odometry o;
    o.stamp = t * 100;
    o.T_odom_base = Pose2(0.1 * static_cast<double>(t), 0.0, 0.0);
    log.Add(o);
    GroundTruthPose gt;
    gt.stamp = t * 100;
    log.Add(gt);
  }
  return log;
}

// Every file below `folder`, by path inside it, with its bytes.
std::map<std::string, std::string> FolderFiles(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), folder).string()] = *ReadFileToString(e.path().string());
  }
  return files;
}

void CopyFolder(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::copy(from, to, fs::copy_options::recursive);
}

Status Stream(const std::string& folder, const SensorLog& log) {
  LS_ASSIGN_OR_RETURN(auto writer, NativeDatasetStreamWriter::Open(folder));
  for (const SensorEvent& event : log) LS_RETURN_IF_ERROR(writer->Add(event));
  return writer->Finish(log);
}

void ExpectSameFolders(const fs::path& expected, const fs::path& actual) {
  const auto a = FolderFiles(expected), b = FolderFiles(actual);
  std::vector<std::string> names_a, names_b;
  for (const auto& [rel, bytes] : a) names_a.push_back(rel);
  for (const auto& [rel, bytes] : b) names_b.push_back(rel);
  ASSERT_EQ(names_a, names_b);
  for (const auto& [rel, bytes] : a) EXPECT_TRUE(b.at(rel) == bytes) << rel;
}

TEST(NativeDatasetStreamWriterTest, AppendedEventsGiveTheFolderWriteNativeDatasetWrites) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const SensorLog log = AwkwardLog(tmp.path() / "src");
  ASSERT_TRUE(WriteNativeDataset(tmp.File("whole"), log).ok());
  const Status s = Stream(tmp.File("streamed"), log);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ExpectSameFolders(tmp.path() / "whole", tmp.path() / "streamed");
  // What the log needs of the format is there: the longest scans' columns
  // and the order of the tie at 2000 ns.
  const auto files = FolderFiles(tmp.path() / "streamed");
  EXPECT_EQ(files.count("event_order.csv"), 1u);
  EXPECT_NE(files.at("laser_front.csv").find(",r4\n"), std::string::npos);
  EXPECT_EQ(files.count("rgb/3000_1.png"), 1u);
  EXPECT_EQ(files.count("rgb/3500.png"), 1u);
}

TEST(NativeDatasetStreamWriterTest, OverAnExistingDatasetItRemovesWhatTheNewLogDoesNotUse) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  // The old dataset has a rear laser, event_order.csv and images; the new
  // log has none of them.
  ASSERT_TRUE(WriteNativeDataset(tmp.File("old"), AwkwardLog(tmp.path() / "src")).ok());
  CopyFolder(tmp.path() / "old", tmp.path() / "whole");
  CopyFolder(tmp.path() / "old", tmp.path() / "streamed");
  // A second name for the old files the writer replaces: they must be
  // replaced by rename, never written through the staging copy's links.
  const std::string old_odometry = *ReadFileToString(tmp.File("streamed/odometry.csv"));
  fs::create_hard_link(tmp.path() / "streamed/odometry.csv", tmp.path() / "kept_odometry.csv");
  const SensorLog log = PlainLog();
  ASSERT_TRUE(WriteNativeDataset(tmp.File("whole"), log).ok());
  const Status s = Stream(tmp.File("streamed"), log);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ExpectSameFolders(tmp.path() / "whole", tmp.path() / "streamed");
  const auto files = FolderFiles(tmp.path() / "streamed");
  EXPECT_EQ(files.count("event_order.csv"), 0u);
  EXPECT_EQ(files.count("laser_rear.csv"), 0u);
  EXPECT_EQ(files.count("rgb/3000.png"), 0u);
  EXPECT_EQ(*ReadFileToString(tmp.File("kept_odometry.csv")), old_odometry);
  EXPECT_NE(files.at("odometry.csv"), old_odometry);
}

TEST(NativeDatasetStreamWriterTest, AnEventOlderThanTheLastFailsNamingBothStampsAndKeepsTheOldDataset) {
  testing::TempDir tmp;
  const SensorLog old_log = PlainLog();
  ASSERT_TRUE(WriteNativeDataset(tmp.File("ds"), old_log).ok());
  const auto before = FolderFiles(tmp.path() / "ds");
  {
    auto writer = NativeDatasetStreamWriter::Open(tmp.File("ds"));
    ASSERT_TRUE(writer.ok()) << writer.status().ToString();
    ASSERT_TRUE((*writer)->Add(Scan("front", 500, {1.0f})).ok());
    const Status late = (*writer)->Add(Scan("front", 400, {1.0f}));
    EXPECT_EQ(late.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(late.message().find("400 ns"), std::string::npos) << late.message();
    EXPECT_NE(late.message().find("500 ns"), std::string::npos) << late.message();
    // The write cannot be finished after it.
    EXPECT_FALSE((*writer)->Finish(old_log).ok());
  }
  EXPECT_EQ(FolderFiles(tmp.path() / "ds"), before);
  // Nothing of the writer is left beside the dataset.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(tmp.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"ds"});
}

TEST(NativeDatasetStreamWriterTest, AValueTheFormatCannotHoldFailsTheAddAndAnUnfinishedWriteKeepsTheOldDataset) {
  testing::TempDir tmp;
  ASSERT_TRUE(WriteNativeDataset(tmp.File("ds"), PlainLog()).ok());
  const auto before = FolderFiles(tmp.path() / "ds");
  {
    auto writer = NativeDatasetStreamWriter::Open(tmp.File("ds"));
    ASSERT_TRUE(writer.ok());
    for (const SensorEvent& event : AwkwardLog(tmp.path())) ASSERT_TRUE((*writer)->Add(event).ok());
    Odometry bad;
    bad.stamp = 5000;
    bad.v_mps = std::nan("");
    const Status s = (*writer)->Add(bad);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("odometry at stamp 5000 ns"), std::string::npos) << s.message();
  }  // dropped without Finish
  EXPECT_EQ(FolderFiles(tmp.path() / "ds"), before);
}

}  // namespace
}  // namespace locstudio
