#include "engine/io/native_dataset.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>

#include "engine/core/file_util.h"
#include "engine/io/csv_row.h"
#include "engine/io/image_io.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

// Bit equality (so -0.0 != 0.0 and NaN == NaN of the same payload).
template <typename T>
bool Same(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
#define EXPECT_SAME(a, b) \
  EXPECT_TRUE(Same(a, b)) << #a << " = " << FormatShortest(a) << ", " << #b << " = " << FormatShortest(b)

// What a Pose3 holding `p`'s exact quaternion looks like: Pose3's
// constructor re-normalizes, which may move a unit quaternion by an ulp.
Pose3 Rebuilt(const Pose3& p) { return Pose3(p.rotation(), p.translation()); }

void ExpectSamePose(const Pose2& a, const Pose2& b) {
  EXPECT_SAME(a.x(), b.x());
  EXPECT_SAME(a.y(), b.y());
  EXPECT_SAME(a.yaw(), b.yaw());
}

void ExpectSamePose(const Pose3& original, const Pose3& read) {
  const Pose3 a = Rebuilt(original);
  for (int i = 0; i < 3; ++i) EXPECT_SAME(a.translation()[i], read.translation()[i]);
  for (int i = 0; i < 4; ++i) EXPECT_SAME(a.rotation().coeffs()[i], read.rotation().coeffs()[i]);
}

Image TestImage(int w, int h, int channels, PixelType type, int seed) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = channels;
  im.type = type;
  im.data.resize(static_cast<std::size_t>(w * h) * im.BytesPerPixel());
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(i * 31 + seed);
  return im;
}

LaserScan Scan(const std::string& sensor, Timestamp stamp, Pose2 T_base_laser, std::vector<float> ranges) {
  LaserScan s;
  s.sensor = sensor;
  s.stamp = stamp;
  s.T_base_laser = T_base_laser;
  s.angle_min_rad = -1.5707964f;
  s.angle_increment_rad = 0.1f + 0.2f;
  s.range_min_m = 1e-45f;  // the smallest float (subnormal)
  s.range_max_m = 3.4e38f;
  s.ranges_m = std::move(ranges);
  return s;
}

// Every event type, awkward values, equal stamps across streams in an
// order the default merge would not give, frames from buffers and files.
SensorLog MakeLog(const fs::path& image_dir) {
  SensorLog log;
  log.name = "demo \"quoted\": #1\ttab";
  log.params = {{"robot", "pioneer"},  {"odd key: #1", "value with \"quotes\", \\ and\ttab"},
                {"empty", ""},         {"number", "0.30000000000000004"},
                {"unicode", "Zürich"}, {"null", "null"}};
  log.has_camera = true;
  log.camera.fx = 517.3;
  log.camera.cy = 0.1 + 0.2;
  log.camera.distortion = {0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
  log.camera.width = 320;
  log.extrinsics = {
      {"front", Pose3(Eigen::Quaterniond(0.9, 0.1, 0.2, 0.3), Eigen::Vector3d(0.1 + 0.2, 1e-300, -1e300))},
      {"camera", Pose3()}};
  const Pose2 front(0.1 + 0.2, -1e-300, 3.0);
  const float inf = std::numeric_limits<float>::infinity();
  LaserScan s1 = Scan("front", 1000, front,
                      {0.1f, 0.2f, inf, -inf, 1e-38f, 12345.678f, -0.0f, std::numeric_limits<float>::quiet_NaN()});
  s1.has_odom_pose = true;
  s1.T_odom_base = Pose2(0.1 + 0.2, 1e300, -2.5);
  log.Add(s1);
  log.Add(Scan("rear", 1000, Pose2(-0.2, 0, M_PI), {}));
  log.Add(Scan("front", 3000, front, {1.0f}));
  Odometry o;
  o.stamp = 5000;
  o.T_odom_base = Pose2(1e-300, -1e300, 0.1);
  o.v_mps = 0.1 + 0.2;
  o.omega_rps = -0.0;
  log.Add(o);
  log.Add(Scan("front", 5000, front, {2.0f, 3.0f}));  // after the odometry of the same stamp
  Imu imu;
  imu.stamp = 5000;
  imu.gyro_rps = Eigen::Vector3d(1e-300, 2.5, -3);
  imu.accel_mps2 = Eigen::Vector3d(0.1 + 0.2, 9.81, -1e300);
  log.Add(imu);
  imu.stamp = 6000;
  imu.has_gyro = false;
  log.Add(imu);
  GroundTruthPose gt;
  gt.stamp = -7;  // before the epoch
  gt.T_world_base = Pose3(Eigen::Quaterniond(0.3, -0.1, 0.2, 0.9), Eigen::Vector3d(0.1 + 0.2, 1e-300, 4e300));
  log.Add(gt);
  gt.stamp = std::numeric_limits<Timestamp>::max();
  gt.T_world_base = Pose3();
  log.Add(gt);
  RgbdFrame memory;
  memory.stamp = 8000;
  memory.depth_stamp = 7990;
  memory.SetRgb(TestImage(4, 3, 3, PixelType::kU8, 1));
  memory.SetDepth(TestImage(4, 3, 1, PixelType::kU16, 2));
  log.Add(memory);
  RgbdFrame grey_only;     // grey colour image, no depth at all
  grey_only.stamp = 8000;  // same stamp as the frame above: unique file names
  grey_only.depth_stamp = 8000;
  grey_only.SetRgb(TestImage(2, 2, 1, PixelType::kU8, 3));
  log.Add(grey_only);
  RgbdFrame files;  // images given by path: a PNG (copied) and another name (re-encoded)
  files.stamp = 9000;
  files.depth_stamp = 9001;
  EXPECT_TRUE(WritePng((image_dir / "c.png").string(), TestImage(3, 2, 3, PixelType::kU8, 4)).ok());
  EXPECT_TRUE(WritePng((image_dir / "d.image").string(), TestImage(3, 2, 1, PixelType::kU16, 5)).ok());
  files.rgb_path = (image_dir / "c.png").string();
  files.depth_path = (image_dir / "d.image").string();
  files.SetLoader(MakeFileImageLoader());
  log.Add(files);
  RgbdFrame empty;
  empty.stamp = 9500;
  log.Add(empty);
  return log;
}

void ExpectSameImage(const RgbdFrame& a, const RgbdFrame& b, bool depth) {
  const bool has = depth ? (a.HasDepthBuffer() || !a.depth_path.empty()) : (a.HasRgbBuffer() || !a.rgb_path.empty());
  const std::string& b_path = depth ? b.depth_path : b.rgb_path;
  if (!has) {
    EXPECT_TRUE(b_path.empty());
    return;
  }
  auto ia = depth ? a.Depth() : a.Rgb();
  auto ib = depth ? b.Depth() : b.Rgb();
  ASSERT_TRUE(ia.ok() && ib.ok()) << ia.status().ToString() << " / " << ib.status().ToString();
  EXPECT_EQ((*ia)->width, (*ib)->width);
  EXPECT_EQ((*ia)->height, (*ib)->height);
  EXPECT_EQ((*ia)->channels, (*ib)->channels);
  EXPECT_EQ((*ia)->type, (*ib)->type);
  EXPECT_EQ((*ia)->data, (*ib)->data);
}

void ExpectSameEvent(const SensorEvent& ea, const SensorEvent& eb) {
  ASSERT_EQ(ea.index(), eb.index());
  ASSERT_EQ(StampOf(ea), StampOf(eb));
  if (const auto* a = std::get_if<LaserScan>(&ea)) {
    const auto& b = std::get<LaserScan>(eb);
    EXPECT_EQ(a->sensor, b.sensor);
    EXPECT_SAME(a->angle_min_rad, b.angle_min_rad);
    EXPECT_SAME(a->angle_increment_rad, b.angle_increment_rad);
    EXPECT_SAME(a->range_min_m, b.range_min_m);
    EXPECT_SAME(a->range_max_m, b.range_max_m);
    ASSERT_EQ(a->ranges_m.size(), b.ranges_m.size());
    for (std::size_t i = 0; i < a->ranges_m.size(); ++i) EXPECT_SAME(a->ranges_m[i], b.ranges_m[i]);
    ExpectSamePose(a->T_base_laser, b.T_base_laser);
    EXPECT_EQ(a->has_odom_pose, b.has_odom_pose);
    ExpectSamePose(a->T_odom_base, b.T_odom_base);
  } else if (const auto* o = std::get_if<Odometry>(&ea)) {
    const auto& p = std::get<Odometry>(eb);
    ExpectSamePose(o->T_odom_base, p.T_odom_base);
    EXPECT_SAME(o->v_mps, p.v_mps);
    EXPECT_SAME(o->omega_rps, p.omega_rps);
  } else if (const auto* m = std::get_if<Imu>(&ea)) {
    const auto& n = std::get<Imu>(eb);
    for (int i = 0; i < 3; ++i) EXPECT_SAME(m->gyro_rps[i], n.gyro_rps[i]);
    for (int i = 0; i < 3; ++i) EXPECT_SAME(m->accel_mps2[i], n.accel_mps2[i]);
    EXPECT_EQ(m->has_gyro, n.has_gyro);
  } else if (const auto* f = std::get_if<RgbdFrame>(&ea)) {
    const auto& g = std::get<RgbdFrame>(eb);
    EXPECT_EQ(f->depth_stamp, g.depth_stamp);
    EXPECT_FALSE(g.HasRgbBuffer() || g.HasDepthBuffer());  // loaded lazily
    ExpectSameImage(*f, g, false);
    ExpectSameImage(*f, g, true);
  } else {
    ExpectSamePose(std::get<GroundTruthPose>(ea).T_world_base, std::get<GroundTruthPose>(eb).T_world_base);
  }
}

void ExpectSameLog(const SensorLog& a, const SensorLog& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.params, b.params);
  EXPECT_EQ(a.has_camera, b.has_camera);
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  EXPECT_SAME(a.camera.fx, b.camera.fx);
  EXPECT_SAME(a.camera.fy, b.camera.fy);
  EXPECT_SAME(a.camera.cx, b.camera.cx);
  EXPECT_SAME(a.camera.cy, b.camera.cy);
  EXPECT_SAME(a.camera.depth_scale, b.camera.depth_scale);
  EXPECT_EQ(a.camera.distortion, b.camera.distortion);
  ASSERT_EQ(a.extrinsics.size(), b.extrinsics.size());
  for (std::size_t i = 0; i < a.extrinsics.size(); ++i) {
    EXPECT_EQ(a.extrinsics[i].sensor, b.extrinsics[i].sensor);
    ExpectSamePose(a.extrinsics[i].T_base_sensor, b.extrinsics[i].T_base_sensor);
  }
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("event " + std::to_string(i));
    ExpectSameEvent(a[i], b[i]);
  }
}

TEST(NativeDataset, RoundTripIsBitExactForEveryEventType) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const SensorLog log = MakeLog(tmp.path() / "src");
  const std::string folder = (tmp.path() / "ds").string();
  std::vector<double> fractions;
  const ProgressFn progress = [&](double f, std::string_view) { fractions.push_back(f); };
  ASSERT_TRUE(WriteNativeDataset(folder, log, progress).ok());
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_EQ(fractions.back(), 1.0);
  // The odometry before the scan at t=5000 needs the explicit order file.
  EXPECT_TRUE(fs::exists(tmp.path() / "ds/event_order.csv"));
  auto back = ReadNativeDataset(folder);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->source, folder);
  ExpectSameLog(log, *back);
}

// Drains a stream into a log, copying each event.
SensorLog Drain(SensorStream& stream, std::vector<double>* fractions = nullptr) {
  SensorLog out;
  static_cast<SensorLogInfo&>(out) = stream.info();
  while (const SensorEvent* e = stream.Next()) {
    out.Add(*e);
    if (fractions != nullptr) fractions->push_back(stream.Fraction());
  }
  return out;
}

TEST(NativeDataset, TheStreamGivesTheLogsEventsInLogOrder) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const SensorLog log = MakeLog(tmp.path() / "src");
  const std::string folder = (tmp.path() / "ds").string();
  ASSERT_TRUE(WriteNativeDataset(folder, log).ok());
  ASSERT_TRUE(fs::exists(tmp.path() / "ds/event_order.csv"));  // merged by the order file
  for (int pass = 0; pass < 2; ++pass) {                       // every Open starts over
    auto stream = OpenNativeDatasetStream(folder);
    ASSERT_TRUE(stream.ok()) << stream.status().ToString();
    std::vector<double> fractions;
    const SensorLog back = Drain(**stream, &fractions);
    ASSERT_TRUE((*stream)->status().ok()) << (*stream)->status().ToString();
    EXPECT_EQ(back.source, folder);
    ExpectSameLog(log, back);
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
    EXPECT_DOUBLE_EQ((*stream)->Fraction(), 1.0);
    EXPECT_EQ((*stream)->Next(), nullptr);  // stays at the end
  }
  // Without ties the files are merged by stamp: the same events again.
  SensorLog plain;
  for (const auto& e : log) {
    if (KindOf(e) != SensorKind::kOdometry) plain.Add(e);
  }
  const std::string plain_folder = (tmp.path() / "plain").string();
  ASSERT_TRUE(WriteNativeDataset(plain_folder, plain).ok());
  ASSERT_FALSE(fs::exists(tmp.path() / "plain/event_order.csv"));
  auto stream = OpenNativeDatasetStream(plain_folder);
  ASSERT_TRUE(stream.ok());
  ExpectSameLog(plain, Drain(**stream));
}

TEST(NativeDataset, TheStreamReadsOnlyTheKindsAsked) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const SensorLog log = MakeLog(tmp.path() / "src");
  const std::string folder = (tmp.path() / "ds").string();
  ASSERT_TRUE(WriteNativeDataset(folder, log).ok());
  // A broken laser file does not matter to a ground-truth reader.
  testing::WriteText(folder + "/laser_front.csv", "garbage\n");
  NativeDatasetStreamOptions options;
  options.kinds = 1u << static_cast<unsigned>(SensorKind::kGroundTruth);
  auto stream = OpenNativeDatasetStream(folder, options);
  ASSERT_TRUE(stream.ok()) << stream.status().ToString();
  const SensorLog gt = Drain(**stream);
  ASSERT_TRUE((*stream)->status().ok()) << (*stream)->status().ToString();
  ASSERT_EQ(gt.size(), log.Count(SensorKind::kGroundTruth));
  EXPECT_EQ(gt.Count(SensorKind::kGroundTruth), gt.size());
  EXPECT_FALSE(OpenNativeDatasetStream(folder).ok());  // all kinds: the laser file's header is checked at open
}

TEST(NativeDataset, AStreamStopsAtAMalformedRowNamingFileAndLine) {
  testing::TempDir tmp;
  const std::string folder = (tmp.path() / "ds").string();
  SensorLog log;
  for (int i = 0; i < 50; ++i) {
    Odometry o;
    o.stamp = 1000 * i;
    o.T_odom_base = Pose2(0.1 * i, 0, 0);
    log.Add(o);
  }
  ASSERT_TRUE(WriteNativeDataset(folder, log).ok());
  std::string text = *ReadFileToString(folder + "/odometry.csv");
  text += "50000,1,2,3,4\n";  // line 52: a field short
  testing::WriteText(folder + "/odometry.csv", text);
  auto stream = OpenNativeDatasetStream(folder);
  ASSERT_TRUE(stream.ok()) << stream.status().ToString();
  std::size_t n = 0;
  while ((*stream)->Next() != nullptr) ++n;
  EXPECT_EQ(n, 49u);  // the row before the bad one is the head read ahead
  EXPECT_EQ((*stream)->status().message(),
            folder + "/odometry.csv:52: expected 6 fields (stamp_ns,x,y,yaw,v,omega), got 5");
  EXPECT_EQ(ReadNativeDataset(folder).status().message(), (*stream)->status().message());
}

TEST(NativeDataset, FilesHoldShortestRoundTripText) {
  testing::TempDir tmp;
  SensorLog log;
  Odometry o;
  o.stamp = 1305031102175304123;
  o.T_odom_base = Pose2(0.1 + 0.2, 1e-300, 0.5);
  o.v_mps = 0.1;
  log.Add(o);
  ASSERT_TRUE(WriteNativeDataset((tmp.path() / "ds").string(), log).ok());
  EXPECT_EQ(*ReadFileToString((tmp.path() / "ds/odometry.csv").string()),
            "stamp_ns,x,y,yaw,v,omega\n1305031102175304123,0.30000000000000004,1e-300,0.5,0.1,0\n");
  EXPECT_FALSE(fs::exists(tmp.path() / "ds/event_order.csv"));  // no ties: not needed
  const std::string yaml = *ReadFileToString((tmp.path() / "ds/dataset.yaml").string());
  EXPECT_NE(yaml.find("format: locstudio-dataset\nschema_version: 1\n"), std::string::npos) << yaml;
}

std::set<std::string> Files(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  }
  return out;
}

TEST(NativeDataset, WritingOverAnExistingDatasetReplacesItsFiles) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const SensorLog big = MakeLog(tmp.path() / "src");
  const fs::path folder = tmp.path() / "ds";
  ASSERT_TRUE(WriteNativeDataset(folder.string(), big).ok());
  testing::WriteText((folder / "notes.txt").string(), "not ours");

  // Read back and written into the same folder: its images are its own files.
  auto again = ReadNativeDataset(folder.string());
  ASSERT_TRUE(again.ok());
  const auto before = Files(folder);
  ASSERT_TRUE(WriteNativeDataset(folder.string(), *again).ok());
  EXPECT_EQ(Files(folder), before);
  auto twice = ReadNativeDataset(folder.string());
  ASSERT_TRUE(twice.ok()) << twice.status().ToString();
  ExpectSameLog(big, *twice);

  // A smaller log over it: the other laser, old images and the order file go.
  SensorLog small;
  small.name = "small";
  small.Add(Scan("front", 10, Pose2(0.1 + 0.2, -1e-300, 3.0), {4.0f}));
  RgbdFrame frame;
  frame.stamp = 20;
  frame.depth_stamp = 20;
  frame.SetRgb(TestImage(2, 1, 3, PixelType::kU8, 9));
  small.Add(frame);
  ASSERT_TRUE(WriteNativeDataset(folder.string(), small).ok());
  EXPECT_EQ(Files(folder), (std::set<std::string>{"dataset.yaml", "laser_front.csv", "odometry.csv", "imu.csv",
                                                  "ground_truth.csv", "rgbd.csv", "rgb/20.png", "notes.txt"}));
  auto read = ReadNativeDataset(folder.string());
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ExpectSameLog(small, *read);
}

TEST(NativeDataset, RewritingAHandMadeDatasetInPlaceKeepsTheLogUsable) {
  testing::TempDir tmp;
  const fs::path folder = tmp.path() / "ds";
  fs::create_directories(folder);
  testing::WriteText((folder / "dataset.yaml").string(), "format: locstudio-dataset\nschema_version: 1\n");
  testing::WriteText((folder / "rgbd.csv").string(),
                     "# hand-made\nstamp_ns,depth_stamp_ns,rgb_file,depth_file\n42,43,rgb/frame1.png,\n");
  const Image image = TestImage(3, 3, 3, PixelType::kU8, 7);
  ASSERT_TRUE(WritePng((folder / "rgb/frame1.png").string(), image).ok());
  auto log = ReadNativeDataset(folder.string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->Count(SensorKind::kRgbd), 1u);
  ASSERT_TRUE(WriteNativeDataset(folder.string(), *log).ok());
  EXPECT_TRUE(fs::exists(folder / "rgb/42.png"));
  // The log in memory still loads from rgb/frame1.png, so that file stays.
  auto rgb = log->All<RgbdFrame>()[0]->Rgb();
  ASSERT_TRUE(rgb.ok()) << rgb.status().ToString();
  EXPECT_EQ((*rgb)->data, image.data);
  auto again = ReadNativeDataset(folder.string());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->All<RgbdFrame>()[0]->rgb_path, (folder / "rgb/42.png").string());
  ExpectSameLog(*log, *again);
}

TEST(NativeDataset, FailedWriteLeavesTheExistingDatasetUntouched) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const SensorLog log = MakeLog(tmp.path() / "src");
  const fs::path folder = tmp.path() / "ds";
  ASSERT_TRUE(WriteNativeDataset(folder.string(), log).ok());
  const auto files = Files(folder);
  const std::string yaml = *ReadFileToString((folder / "dataset.yaml").string());

  SensorLog broken = log;
  RgbdFrame lost;
  lost.stamp = 99999;
  lost.rgb_path = (tmp.path() / "src/gone.png").string();
  broken.Add(lost);
  broken.name = "broken";
  const Status s = WriteNativeDataset(folder.string(), broken);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("gone.png"), std::string::npos) << s.message();
  EXPECT_EQ(Files(folder), files);  // no staging folder left either
  EXPECT_EQ(*ReadFileToString((folder / "dataset.yaml").string()), yaml);
}

TEST(NativeDataset, WriterRejectsWhatTheFormatCannotHold) {
  testing::TempDir tmp;
  const std::string folder = (tmp.path() / "ds").string();
  SensorLog bad_name;
  bad_name.Add(Scan("front/left", 1, Pose2(), {}));
  EXPECT_EQ(WriteNativeDataset(folder, bad_name).code(), StatusCode::kInvalidArgument);
  SensorLog two_mounts;
  two_mounts.Add(Scan("front", 1, Pose2(0.1, 0, 0), {}));
  two_mounts.Add(Scan("front", 2, Pose2(0.2, 0, 0), {}));
  EXPECT_EQ(WriteNativeDataset(folder, two_mounts).code(), StatusCode::kInvalidArgument);
  SensorLog nan_odom;
  Odometry o;
  o.v_mps = std::nan("");
  nan_odom.Add(o);
  EXPECT_EQ(WriteNativeDataset(folder, nan_odom).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(folder + "/dataset.yaml"));
}

TEST(NativeDataset, MalformedFilesGiveErrorsWithFileAndLine) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const fs::path folder = tmp.path() / "ds";
  ASSERT_TRUE(WriteNativeDataset(folder.string(), MakeLog(tmp.path() / "src")).ok());
  const auto error_of = [&](const char* file, const std::string& text) {
    const std::string path = (folder / file).string();
    const std::string saved = *ReadFileToString(path);
    testing::WriteText(path, text);
    auto r = ReadNativeDataset(folder.string());
    testing::WriteText(path, saved);
    return r.ok() ? std::string("ok") : r.status().message();
  };
  const std::string p = folder.string() + "/";
  // (Files are read as the merge reaches their rows: the first data row at
  // once, the others in log order.)
  EXPECT_EQ(error_of("odometry.csv", "stamp_ns,x,y,yaw,v,omega\n# a comment\n1,2,3,x,5,6\n2,2,3,4,5,6\n"),
            p + "odometry.csv:3: expected a finite number for column 'yaw', got 'x'");
  EXPECT_EQ(error_of("imu.csv", "stamp_ns,gx,gy,gz,ax,ay,az,has_gyro\n7000,0,0,0,0,0,0,1\n6500,0,0,0,0,0,0,1\n"),
            p + "imu.csv:3: expected rows in time order, got stamp_ns 6500 after 7000 (line 2)");
  EXPECT_EQ(error_of("odometry.csv", "stamp_ns,x,y,yaw,v\n"),
            p + "odometry.csv:1: expected the header 'stamp_ns,x,y,yaw,v,omega', got 'stamp_ns,x,y,yaw,v'");
  EXPECT_EQ(error_of("imu.csv", "stamp_ns,gx,gy,gz,ax,ay,az,has_gyro\n1.5,0,0,0,0,0,0,1\n"),
            p + "imu.csv:2: expected an integer for column 'stamp_ns', got '1.5'");
  EXPECT_EQ(error_of("imu.csv", "stamp_ns,gx,gy,gz,ax,ay,az,has_gyro\n1,0,0,0,0,0,0,2\n"),
            p + "imu.csv:2: expected 0 or 1 for column 'has_gyro', got '2'");
  EXPECT_EQ(error_of("ground_truth.csv", "stamp_ns,x,y,z,qx,qy,qz,qw\n1,0,0,0,0,0,0,0\n"),
            p + "ground_truth.csv:2: expected a non-zero quaternion qx,qy,qz,qw, got a norm of 0");
  EXPECT_EQ(error_of("laser_rear.csv", std::string("stamp_ns,angle_min,angle_increment,range_min,range_max,has_odom,"
                                                   "odom_x,odom_y,odom_yaw,r0\n1,0,0.1,0,1e39,0,0,0,0,1\n")),
            p + "laser_rear.csv:2: expected a number in float range for column 'range_max', got '1e39'");
  EXPECT_EQ(error_of("laser_rear.csv", std::string("stamp_ns,angle_min,angle_increment,range_min,range_max,has_odom,"
                                                   "odom_x,odom_y,odom_yaw,r0\n1,0,0.1,0,1,0,0,0,0,1,2\n")),
            p + "laser_rear.csv:2: expected 9 to 10 fields (stamp_ns,angle_min,angle_increment,range_min,"
                "range_max,has_odom,odom_x,odom_y,odom_yaw, then up to 1 ranges as the header names), got 11");
  EXPECT_EQ(error_of("rgbd.csv", "stamp_ns,depth_stamp_ns,rgb_file,depth_file\n1,2,a.png\n"),
            p + "rgbd.csv:2: expected 4 fields (stamp_ns,depth_stamp_ns,rgb_file,depth_file), got 3");
  EXPECT_EQ(error_of("event_order.csv", "stream\nodometry\nodometry\n"),
            p + "event_order.csv:3: expected at most 1 'odometry' events, as " + p + "odometry.csv holds, got more");
  EXPECT_EQ(error_of("event_order.csv", "stream\nlaser_side\n"),
            p + "event_order.csv:2: expected a stream name (laser_front,laser_rear,odometry,imu,rgbd,ground_truth), "
                "got 'laser_side'");
  const std::string yaml = *ReadFileToString(p + "dataset.yaml");
  EXPECT_EQ(error_of("dataset.yaml", yaml + "colour: red\n").rfind(p + "dataset.yaml:", 0), 0u);
  EXPECT_NE(error_of("dataset.yaml", yaml + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_EQ(
      error_of("dataset.yaml", "format: locstudio-dataset\nschema_version: 1\nsensors:\n  camera:\n    fx: big\n"),
      p + "dataset.yaml:5: expected a finite number for 'sensors.camera.fx', got 'big'");
  EXPECT_EQ(error_of("dataset.yaml",
                     "format: locstudio-dataset\nschema_version: 1\nsensors:\n  lasers:\n"
                     "    side:\n      T_base_laser: {x_m: 0}\n"),
            p + "dataset.yaml:6: laser 'side': expected its scans in laser_side.csv, which does not exist");
  EXPECT_NE(error_of("dataset.yaml", "format: locstudio-dataset\nschema_version: 2\n").find("newer"),
            std::string::npos);
  EXPECT_NE(error_of("dataset.yaml", "format: [unclosed\n").find("dataset.yaml:"), std::string::npos);
  EXPECT_FALSE(ReadNativeDataset((tmp.path() / "nothing").string()).ok());
}

TEST(NativeDataset, FuzzedFilesGiveAValueOrAnErrorNamingTheFile) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "src");
  const fs::path folder = tmp.path() / "ds";
  ASSERT_TRUE(WriteNativeDataset(folder.string(), MakeLog(tmp.path() / "src")).ok());
  int variants = 0, errors = 0;
  for (const char* file : {"dataset.yaml", "laser_front.csv", "laser_rear.csv", "odometry.csv", "imu.csv",
                           "ground_truth.csv", "rgbd.csv", "event_order.csv"}) {
    const std::string path = (folder / file).string();
    const std::string valid = *ReadFileToString(path);
    for (const auto& m : testing::Mutate(valid, 3)) {
      testing::WriteText(path, m.text);
      auto r = ReadNativeDataset(folder.string());
      ++variants;
      if (r.ok()) continue;
      ++errors;
      EXPECT_NE(r.status().message().find(path), std::string::npos)
          << file << ", " << m.name << ": " << r.status().message();
    }
    testing::WriteText(path, valid);
  }
  EXPECT_GT(errors, variants / 4);
  EXPECT_TRUE(ReadNativeDataset(folder.string()).ok());
}

}  // namespace
}  // namespace locstudio
