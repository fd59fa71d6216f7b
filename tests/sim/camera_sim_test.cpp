// The simulator's RGB-D camera: visible-people ground truth with wall
// occlusion, depth noise statistics, the frames in the log (order, metadata,
// determinism, fork order) and the native dataset round trip of the images.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "engine/core/file_util.h"
#include "engine/io/image_io.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_frame_writer.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

class CameraSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = OffscreenContext::Create(1, 1);
    ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
    ctx_ = std::move(*ctx);
    ASSERT_TRUE(ctx_->MakeCurrent().ok());
  }

  std::unique_ptr<CameraSim> MakeCamera(const CameraSettings& settings, const World& world) {
    auto cam = CameraSim::Create(settings, world, "textured", 7, 8, OffscreenContext::GetProcFn());
    EXPECT_TRUE(cam.ok()) << cam.status().ToString();
    return cam.ok() ? std::move(*cam) : nullptr;
  }

  std::unique_ptr<OffscreenContext> ctx_;
};

World Room(bool inner_wall) {
  std::vector<WallSegment> walls = {
      {{0, 0}, {12, 0}, ""}, {{12, 0}, {12, 4}, ""}, {{12, 4}, {0, 4}, ""}, {{0, 4}, {0, 0}, ""}};
  if (inner_wall) walls.push_back({{6, 1}, {6, 3}, "", WallChange::kNone});
  return World::FromWalls(walls, {}, "textured", 0.05, 1.0, {{1, 2}}).value();
}

TEST_F(CameraSimTest, WallsHidePeopleFromTheVisibleCount) {
  CameraSettings settings;
  settings.x_m = 0.1;
  settings.people_range_m = 8.0;
  const Pose2 robot(1.0, 2.0, 0.0);  // camera at (1.1, 2) looking along +x
  const std::vector<CameraPerson> people = {
      {{4.0, 2.0}, 0.25, 1.7, 0},   // in front: visible
      {{8.0, 2.0}, 0.25, 1.7, 1},   // behind the inner wall x = 6, y in [1, 3]
      {{8.0, 3.6}, 0.25, 1.7, 2},   // the ray passes above the wall's end (y = 3.14 at x = 6): visible
      {{0.5, 2.0}, 0.25, 1.7, 3},   // behind the camera
      {{11.0, 1.0}, 0.25, 1.7, 4},  // 10 m away: beyond people_range
      {{3.0, 0.3}, 0.25, 1.7, 5},   // 45 degrees to the right: outside the 62 degree field of view
  };
  const World walled = Room(true);
  auto cam = MakeCamera(settings, walled);
  ASSERT_NE(cam, nullptr);
  EXPECT_EQ(cam->CountVisible(robot, people, walled.grid()), 2);
  const World open = Room(false);
  EXPECT_EQ(cam->CountVisible(robot, people, open.grid()), 3);
  // Turned around, only the one behind is in view.
  EXPECT_EQ(cam->CountVisible(Pose2(1.0, 2.0, M_PI), people, open.grid()), 1);
}

TEST_F(CameraSimTest, DepthNoiseAtAFixedRangeHasTheConfiguredSigma) {
  CameraSettings settings;
  settings.x_m = 0.0;
  settings.depth_sigma_a_m = 0.004;
  settings.depth_sigma_b_per_m = 0.0016;  // sigma(3 m) = 0.004 + 0.0144 = 0.0184 m
  settings.color_sigma = 0.0;
  const World world =
      World::FromWalls({{{4, -20}, {4, 20}, ""}, {{-2, -20}, {-2, 20}, ""}}, {}, "plain", 0.05, 1.0, {{1, 0}}).value();
  auto cam = MakeCamera(settings, world);
  ASSERT_NE(cam, nullptr);
  auto frame = cam->Capture(0, Pose2(1.0, 0.0, 0.0), {});  // the wall is 3 m ahead
  ASSERT_TRUE(frame.ok()) << frame.status().ToString();
  const Image& depth = **frame->Depth();
  ASSERT_EQ(depth.type, PixelType::kU16);
  const auto* raw = reinterpret_cast<const std::uint16_t*>(depth.data.data());
  double sum = 0, sq = 0;
  long n = 0;
  for (int v = 100; v < 380; ++v) {  // rows that see the wall (not floor or ceiling)
    for (int u = 0; u < 640; ++u) {
      const double e = raw[v * 640 + u] / 5000.0 - 3.0;
      sum += e;
      sq += e * e;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  EXPECT_NEAR(sd, 0.0184, 0.05 * 0.0184);
  EXPECT_NEAR(mean, 0.0, 0.0005);
}

Scenario CameraRoom() {
  Scenario sc = sim_testing::RoomScenario(10, 6);
  sc.settings.duration_s = 1.0;
  sc.waypoints = {{1, 1, 0, 0}, {8, 4, 0, 0}};
  sc.people = {{}};
  sc.people[0].count = 2;
  sc.people[0].has_spawn_box = true;
  sc.people[0].spawn_min = {3, 2};
  sc.people[0].spawn_max = {7, 5};
  sc.camera.enabled = true;
  sc.camera.width = 160;
  sc.camera.height = 120;
  sc.camera.fx = sc.camera.fy = 130;
  return sc;
}

TEST(CameraSimulationTest, FramesAreInTheLogWithIntrinsicsExtrinsicsAndTruth) {
  const Scenario sc = CameraRoom();
  auto r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const SensorLog& log = r->log;
  ASSERT_EQ(log.Count(SensorKind::kRgbd), 31u);
  EXPECT_TRUE(log.has_camera);
  EXPECT_EQ(log.camera.width, 160);
  EXPECT_DOUBLE_EQ(log.camera.cx, 79.5);
  bool has_extrinsics = false;
  for (const auto& e : log.extrinsics) has_extrinsics |= e.sensor == "camera";
  EXPECT_TRUE(has_extrinsics);
  ASSERT_EQ(r->camera_truth.size(), 31u);
  std::string visible;
  for (const auto& t : r->camera_truth) visible += (visible.empty() ? "" : ",") + std::to_string(t.visible_people);
  EXPECT_EQ(log.params.at("sim.camera.visible_people"), visible);
  const auto frames = log.All<RgbdFrame>();
  const Image& rgb = **frames[5]->Rgb();
  EXPECT_EQ(rgb.width, 160);
  EXPECT_EQ(rgb.channels, 3);
  // Ties: laser, odometry, imu, rgbd, ground truth.
  for (std::size_t i = 1; i < log.size(); ++i) {
    if (StampOf(log[i - 1]) == StampOf(log[i])) {
      const auto rank = [](const SensorEvent& e) {
        const int k = static_cast<int>(KindOf(e));
        return k == static_cast<int>(SensorKind::kGroundTruth) ? 10 : k;
      };
      ASSERT_LT(rank(log[i - 1]), rank(log[i])) << i;
    }
  }
}

TEST(CameraSimulationTest, SameSeedSameImagesAndTheCameraLeavesTheOtherStreamsUnchanged) {
  const Scenario sc = CameraRoom();
  auto a = Simulate(sc);
  auto b = Simulate(sc);
  ASSERT_TRUE(a.ok() && b.ok());
  sim_testing::ExpectSameLog(a->log, b->log);
  Scenario off = sc;
  off.camera.enabled = false;
  auto c = Simulate(off);
  ASSERT_TRUE(c.ok());
  const auto sa = a->log.All<LaserScan>(), sc_ = c->log.All<LaserScan>();
  ASSERT_EQ(sa.size(), sc_.size());
  for (std::size_t i = 0; i < sa.size(); ++i) ASSERT_EQ(sa[i]->ranges_m, sc_[i]->ranges_m);
  EXPECT_TRUE(
      sim_testing::SamePose2(a->log.All<Odometry>().back()->T_odom_base, c->log.All<Odometry>().back()->T_odom_base));
  EXPECT_EQ(c->log.Count(SensorKind::kRgbd), 0u);
  Scenario other = sc;
  other.settings.seed += 1;
  auto d = Simulate(other);
  ASSERT_TRUE(d.ok());
  EXPECT_NE((*a->log.All<RgbdFrame>()[3]->Depth())->data, (*d->log.All<RgbdFrame>()[3]->Depth())->data);
}

// Mean absolute difference of two 8-bit images of the same size, per value.
double MeanAbsDifference(const Image& a, const Image& b) {
  EXPECT_EQ(a.data.size(), b.data.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < a.data.size() && i < b.data.size(); ++i) sum += std::abs(int(a.data[i]) - int(b.data[i]));
  return a.data.empty() ? 0.0 : sum / static_cast<double>(a.data.size());
}

TEST(CameraSimulationTest, TextureSeedPinsThePostersWhateverTheRunsSeed) {
  Scenario a = CameraRoom();
  a.people.clear();  // their paths follow the seed
  a.camera.color_sigma = 0.0;
  a.settings.seed = 3;
  Scenario b = a;
  b.settings.seed = 4;
  Scenario pinned_a = a, pinned_b = b;
  pinned_a.world.texture_seed = 3;  // the posters of seed 3: a's own
  pinned_b.world.texture_seed = 3;
  EXPECT_NE(WorldTextureSeed(a), WorldTextureSeed(b));
  EXPECT_EQ(WorldTextureSeed(pinned_a), WorldTextureSeed(a));
  EXPECT_EQ(WorldTextureSeed(pinned_b), WorldTextureSeed(a));
  auto ra = Simulate(a), rb = Simulate(b), rpa = Simulate(pinned_a), rpb = Simulate(pinned_b);
  ASSERT_TRUE(ra.ok() && rb.ok() && rpa.ok() && rpb.ok());
  const auto fa = ra->log.All<RgbdFrame>(), fb = rb->log.All<RgbdFrame>(), fpa = rpa->log.All<RgbdFrame>(),
             fpb = rpb->log.All<RgbdFrame>();
  ASSERT_EQ(fa.size(), 31u);
  ASSERT_EQ(fb.size(), fa.size());
  ASSERT_EQ(fpb.size(), fa.size());
  double other_world = 0.0;
  for (std::size_t i = 0; i < fa.size(); i += 5) {
    const Image& ia = **fa[i]->Rgb();
    // texture_seed = the run's own seed is the default: the same images.
    EXPECT_TRUE(sim_testing::SameImage(ia, **fpa[i]->Rgb())) << i;
    // Another seed with the same texture_seed: the same posters at the same
    // pose (the path is the seed's too, without noise; colour noise is off).
    EXPECT_TRUE(sim_testing::SameImage(ia, **fpb[i]->Rgb())) << i;
    EXPECT_DOUBLE_EQ(MeanAbsDifference(ia, **fpb[i]->Rgb()), 0.0) << i;
    other_world = std::max(other_world, MeanAbsDifference(ia, **fb[i]->Rgb()));
  }
  EXPECT_GT(other_world, 5.0);  // without texture_seed another seed shows other posters
  EXPECT_EQ(rpb->log.params.at("sim.world.texture_seed"), "3");
}

TEST(CameraSimulationTest, ImagesSurviveTheNativeDatasetRoundTrip) {
  const Scenario sc = CameraRoom();
  auto r = Simulate(sc);
  ASSERT_TRUE(r.ok());
  testing::TempDir dir;
  const Status w = WriteNativeDataset(dir.File("run"), r->log);
  ASSERT_TRUE(w.ok()) << w.ToString();
  auto back = ReadNativeDataset(dir.File("run"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(back->has_camera);
  EXPECT_EQ(back->params.at("sim.camera.visible_people"), r->log.params.at("sim.camera.visible_people"));
  EXPECT_EQ(back->camera.fx, r->log.camera.fx);
  const auto fa = r->log.All<RgbdFrame>(), fb = back->All<RgbdFrame>();
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    ASSERT_EQ(fa[i]->stamp, fb[i]->stamp);
    auto rgb = fb[i]->Rgb();
    auto depth = fb[i]->Depth();
    ASSERT_TRUE(rgb.ok() && depth.ok()) << i;
    ASSERT_TRUE(sim_testing::SameImage(**fa[i]->Rgb(), **rgb)) << "rgb " << i;
    ASSERT_TRUE(sim_testing::SameImage(**fa[i]->Depth(), **depth)) << "depth " << i;
  }
}

// Every file of a dataset folder, by path inside it, with its bytes.
std::map<std::string, std::string> FolderFiles(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(folder)) {
    if (e.is_regular_file()) {
      files[std::filesystem::relative(e.path(), folder).string()] = ReadFileToString(e.path().string()).value();
    }
  }
  return files;
}

TEST(CameraSimulationTest, FramesStreamedToDiskGiveTheSameDatasetAsWritingTheLogAfterwards) {
  const Scenario sc = CameraRoom();
  testing::TempDir dir;
  for (const int level : {0, 1}) {
    NativeDatasetWriteOptions options;
    options.png_compression = level;
    auto in_memory = Simulate(sc);
    ASSERT_TRUE(in_memory.ok());
    const std::string after = dir.File("after" + std::to_string(level));
    ASSERT_TRUE(WriteNativeDataset(after, in_memory->log, options).ok());

    const std::string streamed = dir.File("streamed" + std::to_string(level));
    auto writer = NativeDatasetFrameWriter::Open(streamed, options);
    ASSERT_TRUE(writer.ok()) << writer.status().ToString();
    auto r = Simulate(sc, nullptr, {}, nullptr, nullptr, (*writer)->Sink());
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    // The log's frames no longer hold their images: they load them from the dataset.
    const auto frames = r->log.All<RgbdFrame>();
    ASSERT_EQ(frames.size(), 31u);
    EXPECT_FALSE(frames[4]->HasRgbBuffer());
    EXPECT_EQ(frames[4]->rgb_path, streamed + "/rgb/" + std::to_string(frames[4]->stamp) + ".png");
    const Status s = (*writer)->Finish(r->log);
    ASSERT_TRUE(s.ok()) << s.ToString();
    const auto a = FolderFiles(after), b = FolderFiles(streamed);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.size(), 6u + 2u * 31u);  // dataset.yaml, 5 CSVs, the images
    for (const auto& [rel, bytes] : a) {
      ASSERT_TRUE(b.count(rel) != 0) << rel;
      ASSERT_TRUE(b.at(rel) == bytes) << rel;
    }
    // The simulated images, exactly, through the frames' own loaders.
    const auto fa = in_memory->log.All<RgbdFrame>();
    for (std::size_t i = 0; i < fa.size(); i += 10) {
      ASSERT_TRUE(sim_testing::SameImage(**fa[i]->Rgb(), **frames[i]->Rgb())) << i;
      ASSERT_TRUE(sim_testing::SameImage(**fa[i]->Depth(), **frames[i]->Depth())) << i;
    }
  }
}

TEST(CameraSimulationTest, AFailedStreamedImageWriteStopsTheSimulationNamingTheFile) {
  const Scenario sc = CameraRoom();
  testing::TempDir dir;
  const std::string out = dir.File("run");
  ASSERT_TRUE(WriteNativeDataset(out, Simulate(sc)->log).ok());
  const auto before = FolderFiles(out);
  auto writer = NativeDatasetFrameWriter::Open(out);
  ASSERT_TRUE(writer.ok());
  // A folder where the writer's temporary file of the frame at 0.1 s goes,
  // inside the staging folder the writer opened beside the dataset.
  const std::string pid = std::to_string(::getpid());
  std::string staging;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name.rfind(".locstudio-staging-" + pid + "-", 0) == 0) staging = e.path().string();
  }
  ASSERT_FALSE(staging.empty()) << "no staging folder beside " << out;
  std::filesystem::create_directories(staging + "/depth/100000000.png.tmp." + pid);
  auto r = Simulate(sc, nullptr, {}, nullptr, nullptr, (*writer)->Sink());
  Status s = r.ok() ? (*writer)->Finish(r->log) : r.status();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(out + "/depth/100000000.png"), std::string::npos) << s.ToString();
  writer->reset();
  EXPECT_EQ(FolderFiles(out), before);  // the dataset as it was, no staging left
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

// Frames of the camera presets for a human to look at: colour, and depth in
// false colour (near red .. far blue, black = no depth). Run by hand:
//   LOCSTUDIO_CAMERA_SCREENS=/path test_sim --gtest_also_run_disabled_tests
//     --gtest_filter='*WriteCameraScreenshots'
TEST(CameraSimulationTest, DISABLED_WriteCameraScreenshots) {
  const char* env = std::getenv("LOCSTUDIO_CAMERA_SCREENS");
  const std::string dir = env != nullptr && *env != '\0' ? env : "/tmp";
  for (const auto& [name, times] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"dynamic-corridor", {3.0, 20.0, 62.0}}, {"fast-textureless", {2.0, 9.0}}}) {
    auto sc = LoadScenarioFile((sim_testing::PresetDir(name) / "scenario.yaml").string());
    ASSERT_TRUE(sc.ok());
    sc->settings.duration_s = times.back() + 0.1;
    sc->camera.rate_hz = 10.0;
    auto r = Simulate(*sc);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const auto frames = r->log.All<RgbdFrame>();
    for (const double t : times) {
      const RgbdFrame& f = *frames[static_cast<std::size_t>(std::lround(t * 10.0))];
      const std::string base = dir + "/camera_" + name + "_t" + std::to_string(static_cast<int>(t));
      ASSERT_TRUE(WritePng(base + "_rgb.png", **f.Rgb()).ok());
      const Image& depth = **f.Depth();
      Image fc;
      fc.width = depth.width;
      fc.height = depth.height;
      fc.channels = 3;
      fc.data.resize(static_cast<std::size_t>(depth.width) * depth.height * 3);
      const auto* raw = reinterpret_cast<const std::uint16_t*>(depth.data.data());
      for (std::size_t i = 0; i < fc.data.size() / 3; ++i) {
        const double m = raw[i] / 5000.0, s = std::clamp(m / sc->camera.max_depth_m, 0.0, 1.0);
        const auto c = [](double v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0); };
        fc.data[3 * i] = raw[i] == 0 ? 0 : c(1.5 - 3.0 * std::abs(s - 0.0) + 0.5);
        fc.data[3 * i + 1] = raw[i] == 0 ? 0 : c(1.5 - 3.0 * std::abs(s - 0.5));
        fc.data[3 * i + 2] = raw[i] == 0 ? 0 : c(1.5 - 3.0 * std::abs(s - 1.0) + 0.5);
      }
      ASSERT_TRUE(WritePng(base + "_depth.png", fc).ok());
      std::printf("%s: %d x %d, %d people visible\n", base.c_str(), depth.width, depth.height,
                  r->camera_truth[static_cast<std::size_t>(std::lround(t * 10.0))].visible_people);
    }
  }
}

}  // namespace
}  // namespace locstudio
