#include "engine/io/tum_rgbd.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/core/file_util.h"
#include "engine/io/image_io.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

Timestamp S(const char* seconds) { return *ParseSeconds(seconds); }

// Colour stamps a1..a6 and depth stamps b1..b5 (s). With max_difference
// 0.02 the candidates (|a - b|, a, b), sorted, are
//   (0.002 a2 b2) (0.002 a5 b5) (0.005 a1 b1) (0.010 a4 b5) (0.015 a2 b3) (0.015 a3 b3)
// and the greedy pass takes a2-b2, a5-b5, a1-b1, skips a4-b5 (b5 taken by
// the closer a5) and a2-b3 (a2 taken), takes a3-b3. So a4 and a6 stay
// unmatched although a4 has a depth image within 0.02 s, and b4 is unused.
const char* kRgbStamps[] = {"10.000000", "10.030000", "10.060000", "10.200000", "10.212000", "10.500000"};
const char* kDepthStamps[] = {"10.005000", "10.028000", "10.045000", "10.090000", "10.210000"};

std::string FileList(const char* comment, const char* const* stamps, std::size_t n, const std::string& sub,
                     double shift_s = 0.0) {
  std::string text = std::string("# ") + comment + "\n# file: 'synthetic.bag'\n# timestamp filename\n";
  for (std::size_t i = 0; i < n; ++i) {
    const std::string stamp = FormatSeconds(S(stamps[i]) + SecondsToStamp(shift_s), 6);
    text += stamp + " " + sub + "/" + stamp + ".png\n";
  }
  return text;
}

const char* kAccelerometer =
    "# accelerometer data\n# timestamp ax ay az\n10.001000 0.1 -9.8 0.25\n10.011000 0.0 -9.81 0.125\n";
const char* kGroundTruth =
    "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
    "10.0000 1.0 2.0 3.0 0 0 0 1\n10.0100 1.5 2.0 3.0 0 0 1 1\n";

Image SmallRgb() {
  Image im;
  im.width = 2;
  im.height = 1;
  im.channels = 3;
  im.data = {10, 20, 30, 40, 50, 60};
  return im;
}

Image SmallDepth(std::uint16_t value) {
  Image im;
  im.width = 1;
  im.height = 1;
  im.channels = 1;
  im.type = PixelType::kU16;
  im.data.resize(2);
  std::memcpy(im.data.data(), &value, 2);
  return im;
}

// A sequence folder with the stamps above; the first frame's images exist.
fs::path MakeSequence(const fs::path& root, const std::string& name, double depth_shift_s = 0.0) {
  const fs::path dir = root / name;
  fs::create_directories(dir);
  testing::WriteText((dir / "rgb.txt").string(), FileList("color images", kRgbStamps, 6, "rgb"));
  testing::WriteText((dir / "depth.txt").string(), FileList("depth maps", kDepthStamps, 5, "depth", depth_shift_s));
  testing::WriteText((dir / "accelerometer.txt").string(), kAccelerometer);
  testing::WriteText((dir / "groundtruth.txt").string(), kGroundTruth);
  EXPECT_TRUE(WritePng((dir / "rgb/10.000000.png").string(), SmallRgb()).ok());
  EXPECT_TRUE(
      WritePng((dir / ("depth/" + FormatSeconds(S("10.005") + SecondsToStamp(depth_shift_s), 6) + ".png")).string(),
               SmallDepth(7500))
          .ok());
  return dir;
}

std::vector<std::pair<Timestamp, Timestamp>> Pairs(const SensorLog& log) {
  std::vector<std::pair<Timestamp, Timestamp>> out;
  for (const RgbdFrame* f : log.All<RgbdFrame>()) out.emplace_back(f->stamp, f->depth_stamp);
  return out;
}

TEST(TumRgbd, AssociatesGreedilyByDifferenceLikeAssociatePy) {
  testing::TempDir tmp;
  const fs::path dir = MakeSequence(tmp.path(), "rgbd_dataset_freiburg1_synthetic");
  auto log = ReadTumRgbdSequence(dir.string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const std::vector<std::pair<Timestamp, Timestamp>> expected = {
      {S("10.000"), S("10.005")}, {S("10.030"), S("10.028")}, {S("10.060"), S("10.045")}, {S("10.212"), S("10.210")}};
  EXPECT_EQ(Pairs(*log), expected);
  const auto frames = log->All<RgbdFrame>();
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[1]->rgb_path, (dir / "rgb/10.030000.png").string());
  EXPECT_EQ(frames[1]->depth_path, (dir / "depth/10.028000.png").string());
}

TEST(TumRgbd, OffsetIsAddedToDepthStampsBeforeMatching) {
  testing::TempDir tmp;
  const fs::path dir = MakeSequence(tmp.path(), "seq", -0.5);  // depth clock 0.5 s behind
  auto unshifted = ReadTumRgbdSequence(dir.string());
  ASSERT_TRUE(unshifted.ok());
  EXPECT_EQ(unshifted->Count(SensorKind::kRgbd), 0u);
  TumRgbdOptions options;
  options.offset_s = 0.5;
  auto log = ReadTumRgbdSequence(dir.string(), options);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const std::vector<std::pair<Timestamp, Timestamp>> expected = {
      {S("10.000"), S("9.505")}, {S("10.030"), S("9.528")}, {S("10.060"), S("9.545")}, {S("10.212"), S("9.710")}};
  EXPECT_EQ(Pairs(*log), expected);
}

TEST(TumRgbd, MaxDifferenceIsAStrictBoundInExactNanoseconds) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "seq";
  fs::create_directories(dir);
  testing::WriteText((dir / "rgb.txt").string(), "11.000000 rgb/a.png\n12.000000 rgb/b.png\n");
  testing::WriteText((dir / "depth.txt").string(), "11.020000 depth/a.png\n12.019999999 depth/b.png\n");
  auto log = ReadTumRgbdSequence(dir.string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  // 0.020 s exactly is not below 0.02; 0.019999999 s is.
  EXPECT_EQ(Pairs(*log), (std::vector<std::pair<Timestamp, Timestamp>>{{S("12"), S("12.019999999")}}));
  TumRgbdOptions bad;
  bad.max_difference_s = -1.0;
  EXPECT_EQ(ReadTumRgbdSequence(dir.string(), bad).status().code(), StatusCode::kInvalidArgument);
}

TEST(TumRgbd, ImagesLoadLazilyWithTheirValues) {
  testing::TempDir tmp;
  const fs::path dir = MakeSequence(tmp.path(), "rgbd_dataset_freiburg3_synthetic");
  auto log = ReadTumRgbdSequence(dir.string());
  ASSERT_TRUE(log.ok());
  const RgbdFrame& first = *log->All<RgbdFrame>().front();
  EXPECT_FALSE(first.HasRgbBuffer());
  EXPECT_FALSE(first.HasDepthBuffer());
  auto rgb = first.Rgb();
  auto depth = first.Depth();
  ASSERT_TRUE(rgb.ok() && depth.ok());
  EXPECT_EQ((*rgb)->data, SmallRgb().data);
  ASSERT_EQ((*depth)->type, PixelType::kU16);
  std::uint16_t raw = 0;
  std::memcpy(&raw, (*depth)->data.data(), 2);
  EXPECT_EQ(raw, 7500);
  EXPECT_DOUBLE_EQ(raw / log->camera.depth_scale, 1.5);  // metres
  // The second frame's files do not exist: an error naming the file, on use.
  auto missing = log->All<RgbdFrame>()[1]->Rgb();
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("10.030000.png"), std::string::npos);
}

TEST(TumRgbd, ReadsAccelerometerAndGroundTruth) {
  testing::TempDir tmp;
  auto log = ReadTumRgbdSequence(MakeSequence(tmp.path(), "seq").string());
  ASSERT_TRUE(log.ok());
  const auto imu = log->All<Imu>();
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0]->stamp, S("10.001"));
  EXPECT_FALSE(imu[0]->has_gyro);
  EXPECT_EQ(imu[0]->accel_mps2, Eigen::Vector3d(0.1, -9.8, 0.25));
  EXPECT_EQ(imu[1]->accel_mps2, Eigen::Vector3d(0.0, -9.81, 0.125));
  const auto gt = log->All<GroundTruthPose>();
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[1]->stamp, S("10.01"));
  EXPECT_EQ(gt[1]->T_world_base.translation(), Eigen::Vector3d(1.5, 2.0, 3.0));
  EXPECT_NEAR(gt[1]->T_world_base.Yaw(), M_PI / 2, 1e-12);  // qz = qw: 90 degrees about z
  // Time order across streams: gt 10.000, frame 10.000, imu 10.001, ...
  EXPECT_EQ(StampOf((*log)[0]), S("10.000"));
  for (std::size_t i = 1; i < log->size(); ++i) EXPECT_LE(StampOf((*log)[i - 1]), StampOf((*log)[i]));
}

TEST(TumRgbd, IntrinsicsFollowTheFolderName) {
  testing::TempDir tmp;
  struct Case {
    const char* folder;
    double fx, fy, cx, cy;
    std::vector<double> distortion;
  };
  const Case cases[] = {
      {"rgbd_dataset_freiburg1_xyz", 517.3, 516.5, 318.6, 255.3, {0.2624, -0.9531, -0.0054, 0.0026, 1.1633}},
      {"rgbd_dataset_freiburg2_desk", 520.9, 521.0, 325.1, 249.7, {0.2312, -0.7849, -0.0033, -0.0001, 0.9172}},
      {"rgbd_dataset_freiburg3_long_office_household", 535.4, 539.2, 320.1, 247.6, {}},
      {"my_own_recording", 525.0, 525.0, 319.5, 239.5, {}},
  };
  for (const Case& c : cases) {
    const fs::path dir = tmp.path() / c.folder;
    fs::create_directories(dir);
    testing::WriteText((dir / "rgb.txt").string(), "1.0 rgb/1.png\n");
    testing::WriteText((dir / "depth.txt").string(), "1.01 depth/1.png\n");
    auto log = ReadTumRgbdSequence(dir.string() + "/");  // a trailing slash does not hide the name
    ASSERT_TRUE(log.ok()) << c.folder << ": " << log.status().ToString();
    EXPECT_TRUE(log->has_camera);
    EXPECT_EQ(log->name, c.folder);
    EXPECT_EQ(log->camera.fx, c.fx) << c.folder;
    EXPECT_EQ(log->camera.fy, c.fy) << c.folder;
    EXPECT_EQ(log->camera.cx, c.cx) << c.folder;
    EXPECT_EQ(log->camera.cy, c.cy) << c.folder;
    EXPECT_EQ(log->camera.distortion, c.distortion) << c.folder;
    EXPECT_EQ(log->camera.depth_scale, 5000.0);
    EXPECT_EQ(log->camera.width, 640);
    EXPECT_EQ(log->camera.height, 480);
    EXPECT_EQ(log->Count(SensorKind::kRgbd), 1u);
  }
}

TEST(TumRgbd, AbsoluteImagePathsAreKept) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "seq";
  fs::create_directories(dir);
  const std::string abs_rgb = (tmp.path() / "elsewhere" / "c.png").string();
  testing::WriteText((dir / "rgb.txt").string(), "1.0\t" + abs_rgb + "\n");
  testing::WriteText((dir / "depth.txt").string(), "1.0,depth/1.png\n");  // associate.py also splits on ','
  auto log = ReadTumRgbdSequence(dir.string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->Count(SensorKind::kRgbd), 1u);
  EXPECT_EQ(log->All<RgbdFrame>()[0]->rgb_path, abs_rgb);
  EXPECT_EQ(log->All<RgbdFrame>()[0]->depth_path, (dir / "depth/1.png").string());
}

TEST(TumRgbd, MissingListsAreErrorsNamingThem) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "seq";
  fs::create_directories(dir);
  auto no_rgb = ReadTumRgbdSequence(dir.string());
  ASSERT_FALSE(no_rgb.ok());
  EXPECT_NE(no_rgb.status().message().find("rgb.txt"), std::string::npos);
  testing::WriteText((dir / "rgb.txt").string(), "1.0 rgb/1.png\n");
  auto no_depth = ReadTumRgbdSequence(dir.string());
  ASSERT_FALSE(no_depth.ok());
  EXPECT_NE(no_depth.status().message().find("depth.txt"), std::string::npos);
  EXPECT_FALSE(ReadTumRgbdSequence((tmp.path() / "absent").string()).ok());
}

TEST(TumRgbd, MalformedLinesNameFileAndLine) {
  testing::TempDir tmp;
  const fs::path dir = MakeSequence(tmp.path(), "seq");
  const auto expect_error = [&](const char* file, const std::string& text, const std::string& where) {
    const std::string path = (dir / file).string();
    const std::string saved = *ReadFileToString(path);
    testing::WriteText(path, text);
    auto log = ReadTumRgbdSequence(dir.string());
    ASSERT_FALSE(log.ok()) << file;
    EXPECT_NE(log.status().message().find(path + ":" + where), std::string::npos) << log.status().message();
    testing::WriteText(path, saved);
  };
  expect_error("rgb.txt", "# c\n1.0 a.png\n1.x b.png\n", "3: expected a timestamp");
  expect_error("rgb.txt", "1.0 a.png\n2.0\n", "2: expected 'timestamp filename'");
  expect_error("depth.txt", "1.0 a.png\n1.0 b.png\n", "2: expected a new timestamp");
  expect_error("accelerometer.txt", "1.0 0 0\n", "1: expected 'timestamp ax ay az'");
  expect_error("groundtruth.txt", "# x\n1.0 1 2 3 0 0 0 nan\n", "2: expected a finite number in field 8");
  expect_error("groundtruth.txt", "1.0 1 2 3 0 0 0 0\n", "1: expected a non-zero quaternion");
}

TEST(TumRgbd, FuzzedFilesGiveAValueOrAnErrorNamingTheFile) {
  testing::TempDir tmp;
  const fs::path dir = MakeSequence(tmp.path(), "seq");
  int errors = 0, variants = 0;
  for (const char* file : {"rgb.txt", "depth.txt", "accelerometer.txt", "groundtruth.txt"}) {
    const std::string path = (dir / file).string();
    const std::string valid = *ReadFileToString(path);
    for (const auto& m : testing::Mutate(valid, 7)) {
      testing::WriteText(path, m.text);
      auto log = ReadTumRgbdSequence(dir.string());
      ++variants;
      if (!log.ok()) {
        ++errors;
        EXPECT_NE(log.status().message().find(path), std::string::npos)
            << file << ", " << m.name << ": " << log.status().message();
      }
    }
    testing::WriteText(path, valid);
  }
  EXPECT_GT(errors, variants / 4);  // the mutations do hit the parsers
}

TEST(TumRgbd, RealGroundTruthFileReadsCompletely) {
  LS_REQUIRE_DATA("tum/groundtruth/rgbd_dataset_freiburg1_desk-groundtruth.txt");
  const fs::path real = testing::DataPath("tum/groundtruth/rgbd_dataset_freiburg1_desk-groundtruth.txt");
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "rgbd_dataset_freiburg1_desk";
  fs::create_directories(dir);
  fs::copy_file(real, dir / "groundtruth.txt");  // a temporary copy, removed with the folder
  testing::WriteText((dir / "rgb.txt").string(), "# no images in this test\n");
  testing::WriteText((dir / "depth.txt").string(), "# no images in this test\n");
  auto log = ReadTumRgbdSequence(dir.string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  std::ifstream in(real);
  std::string line, first;
  std::size_t poses = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (poses++ == 0) first = line;
  }
  EXPECT_EQ(log->Count(SensorKind::kGroundTruth), poses);
  EXPECT_GT(poses, 1000u);
  const GroundTruthPose& gt = *log->All<GroundTruthPose>().front();
  EXPECT_EQ(FormatSeconds(gt.stamp, 4), first.substr(0, first.find(' ')));
  EXPECT_EQ(log->camera.fx, 517.3);
}

}  // namespace
}  // namespace locstudio
