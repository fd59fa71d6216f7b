// RGB-D visual odometry (engine/vision/rgbd_vo.h, the RGB-TOF paper's
// Sec. 3) on frames of the simulator's camera (rendered through OSMesa,
// noise off, textured walls): a known motion between two poses is recovered
// to millimetres by RANSAC PnP; a blank image is a failed step, not a zero
// motion; Eq. 9's iteration count against a hand computation; and the "vo"
// and "vo_opencv_rgbd" pipelines on three-frame logs (a failed frame held or
// coasted), with the camera's intrinsics and extrinsics taken from the log.

#include "engine/vision/rgbd_vo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/pipeline/vo_localizer.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/vision/rgbd_vo_opencv.h"

namespace locstudio {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Eq. 9 by hand: P = 0.99, o = 0.5, m = 4: (1 - o)^m = 0.0625,
// log(0.01) / log(0.9375) = -4.60517 / -0.0645385 = 71.355 -> 72 iterations.
// P = 0.999, o = 0.6, m = 4: 0.4^4 = 0.0256, -6.90776 / -0.0259325 = 266.37 -> 267.
TEST(RansacIterations, Equation9) {
  EXPECT_EQ(RansacIterations(0.99, 0.5, 4), 72);
  EXPECT_EQ(RansacIterations(0.999, 0.6, 4), 267);
  // m = 5 (EPnP): 0.5^5 = 0.03125, -4.60517 / -0.0317487 = 145.05 -> 146.
  EXPECT_EQ(RansacIterations(0.99, 0.5, 5), 146);
  EXPECT_EQ(RansacIterations(0.99, 0.0, 4), 1);            // no outliers: one sample
  EXPECT_EQ(RansacIterations(0.999, 0.9, 5, 1000), 1000);  // capped
  EXPECT_EQ(SampleSize(VoPnpSolver::kAp3p), 4);
  EXPECT_EQ(SampleSize(VoPnpSolver::kEpnp), 5);
}

class RgbdVoSimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto ctx = OffscreenContext::Create(1, 1);
    ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
    ctx_ = ctx->release();
    ASSERT_TRUE(ctx_->MakeCurrent().ok());
    settings_.depth_sigma_a_m = 0.0;
    settings_.depth_sigma_b_per_m = 0.0;
    settings_.color_sigma = 0.0;
    // A 4 x 3 m room with textured walls (posters) and a 0.5 m pillar; the
    // robot looks into the far corner, so the points spread over 1.5-4 m.
    const std::vector<WallSegment> walls = {{{0, 0}, {4, 0}, ""},   {{4, 0}, {4, 3}, ""},       {{4, 3}, {0, 3}, ""},
                                            {{0, 3}, {0, 0}, ""},   {{2.5, 1.5}, {3, 1.5}, ""}, {{3, 1.5}, {3, 2}, ""},
                                            {{3, 2}, {2.5, 2}, ""}, {{2.5, 2}, {2.5, 1.5}, ""}};
    auto world = World::FromWalls(walls, {}, "textured", 0.05, 1.0, {{0.5, 0.5}});
    ASSERT_TRUE(world.ok()) << world.status().ToString();
    auto cam = CameraSim::Create(settings_, *world, "textured", 7, 8, OffscreenContext::GetProcFn());
    ASSERT_TRUE(cam.ok()) << cam.status().ToString();
    for (const Pose2& p : {kA, kB}) {
      auto frame = (*cam)->Capture(0, p, {});
      ASSERT_TRUE(frame.ok()) << frame.status().ToString();
      frames_.push_back(*frame);
    }
    cam->reset();  // while the context is current
  }
  static void TearDownTestSuite() {
    frames_.clear();
    delete ctx_;
    ctx_ = nullptr;
  }

  static const Image& Rgb(int i) { return **frames_[static_cast<std::size_t>(i)].Rgb(); }
  static const Image& Depth(int i) { return **frames_[static_cast<std::size_t>(i)].Depth(); }
  static Pose3 CameraAt(const Pose2& p) { return Pose3::FromPose2(p) * CameraMount(settings_); }

  // Start and end of the known motion: 0.15 m forward, 0.05 m left, 4 degrees.
  static inline const Pose2 kA{0.8, 0.9, 0.45};
  static inline const Pose2 kB{0.95, 0.95, 0.45 + 4.0 * kPi / 180.0};
  static inline OffscreenContext* ctx_ = nullptr;
  static inline CameraSettings settings_;
  static inline std::vector<RgbdFrame> frames_;
};

// The rendered depth and poses agree to 0.1 mm; what limits the estimate
// is where the corners of the (mipmapped, perspective-filtered) posters
// fall in each view: ~5 mm and 0.1 degree over this motion (and 0 for no
// motion, when all keypoints are inliers).
constexpr double kToleranceM = 0.008;
constexpr double kToleranceDeg = 0.15;

void ExpectPoseNear(const Pose3& got, const Pose3& want, double metres, double degrees) {
  const Pose3 e = want.Inverse() * got;
  EXPECT_LT(e.translation().norm(), metres) << "error " << e.translation().transpose();
  EXPECT_LT(e.RotationAngle() * 180.0 / kPi, degrees);
}

TEST_F(RgbdVoSimTest, RecoversAKnownMotionToMillimetres) {
  ASSERT_EQ(frames_.size(), 2u);
  for (const VoDetector detector : {VoDetector::kGftt, VoDetector::kOrb}) {
    SCOPED_TRACE(detector == VoDetector::kGftt ? "gftt" : "orb");
    RgbdVoConfig config;
    config.detector = detector;
    auto vo = RgbdVo::Create(config, MakeCameraInfo(settings_));
    ASSERT_TRUE(vo.ok()) << vo.status().ToString();
    (*vo)->Reset(CameraAt(kA));
    auto first = (*vo)->Track(Rgb(0), Depth(0));
    ASSERT_TRUE(first.ok()) << first.status().ToString();
    EXPECT_EQ(first->outcome, VoFrameResult::Outcome::kInitialized);
    EXPECT_GT(first->features, 150);
    auto second = (*vo)->Track(Rgb(1), Depth(1));
    ASSERT_TRUE(second.ok()) << second.status().ToString();
    ASSERT_EQ(second->outcome, VoFrameResult::Outcome::kTracked);
    EXPECT_GT(second->inliers, 60);
    EXPECT_LE(second->inliers, second->matches);
    EXPECT_LE(second->matches, second->features);
    EXPECT_EQ(second->ransac_iterations, RansacIterations(0.999, 0.6, 4, 1000));
    // ORB's keypoints on its coarser pyramid levels are localized coarser.
    const double slack = detector == VoDetector::kOrb ? 1.5 : 1.0;
    ExpectPoseNear(second->T_world_camera, CameraAt(kB), slack * kToleranceM, slack * kToleranceDeg);
  }
}

TEST_F(RgbdVoSimTest, ABlankImageIsAFailureNotAZeroMotion) {
  RgbdVoConfig config;
  auto vo = RgbdVo::Create(config, MakeCameraInfo(settings_));
  ASSERT_TRUE(vo.ok());
  Image grey = Rgb(0);
  std::fill(grey.data.begin(), grey.data.end(), std::uint8_t{128});
  (*vo)->Reset(CameraAt(kA));
  auto blank_first = (*vo)->Track(grey, Depth(0));
  ASSERT_TRUE(blank_first.ok());
  EXPECT_EQ(blank_first->outcome, VoFrameResult::Outcome::kFailed);  // nothing to start a map with
  EXPECT_EQ((*vo)->keyframes(), 0);
  ASSERT_EQ((*vo)->Track(Rgb(0), Depth(0))->outcome, VoFrameResult::Outcome::kInitialized);
  auto blank = (*vo)->Track(grey, Depth(1));
  ASSERT_TRUE(blank.ok());
  EXPECT_FALSE(blank->ok());
  EXPECT_EQ(blank->features, 0);
  EXPECT_EQ(blank->inliers, 0);
  // Tracking resumes against the local map after the gap.
  auto after = (*vo)->Track(Rgb(1), Depth(1));
  ASSERT_TRUE(after.ok());
  ASSERT_EQ(after->outcome, VoFrameResult::Outcome::kTracked);
  ExpectPoseNear(after->T_world_camera, CameraAt(kB), kToleranceM, kToleranceDeg);
}

// A log of frames A, blank, B with the simulator's camera info and mount.
SensorLog ThreeFrameLog(const std::vector<RgbdFrame>& frames, const CameraSettings& settings) {
  SensorLog log;
  log.has_camera = true;
  log.camera = MakeCameraInfo(settings);
  log.extrinsics.push_back({"camera", CameraMount(settings)});
  RgbdFrame a = frames[0], blank = frames[0], b = frames[1];
  Image grey = **frames[0].Rgb();
  std::fill(grey.data.begin(), grey.data.end(), std::uint8_t{128});
  blank.SetRgb(grey);
  a.stamp = a.depth_stamp = 1'000'000'000;
  blank.stamp = blank.depth_stamp = 1'100'000'000;
  b.stamp = b.depth_stamp = 1'200'000'000;
  log.Add(a);
  log.Add(blank);
  log.Add(b);
  return log;
}

TEST_F(RgbdVoSimTest, PipelinesReportTheBasePoseAndTheFailedFrame) {
  const SensorLog log = ThreeFrameLog(frames_, settings_);
  const LocalizerRegistry registry = MakeDefaultRegistry();
  for (const std::string name : {"vo", "vo_opencv_rgbd"}) {
    SCOPED_TRACE(name);
    const LocalizerEntry* entry = registry.Find(name);
    ASSERT_NE(entry, nullptr);
    EXPECT_FALSE(entry->needs_map);
    EXPECT_TRUE(entry->needs_camera);
    auto factory = registry.MakeFactory(name);
    ASSERT_TRUE(factory.ok());
    auto views = (*factory)->Parameters();
    ASSERT_TRUE(views[0].SetFromText("on_failure", "hold").ok());
    auto localizer = (*factory)->Create(nullptr, 1);
    ASSERT_TRUE(localizer.ok()) << localizer.status().ToString();
    EXPECT_EQ((*localizer)->StepKind(), SensorKind::kRgbd);
    auto run = RunLocalizer(log, **localizer, InitialPose::At(kA));
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    ASSERT_EQ(run->diagnostics.size(), 3u);
    EXPECT_FALSE(run->diagnostics[0].tracking_failed);
    EXPECT_TRUE(run->diagnostics[1].tracking_failed);
    EXPECT_FALSE(run->diagnostics[1].updated);
    if (name == "vo") {
      EXPECT_TRUE(run->diagnostics[2].updated);
    }
    ASSERT_EQ(run->trajectory.size(), 3u);
    // Held at A over the blank frame (on_failure: hold).
    EXPECT_LT((run->trajectory.poses()[1].pose.translation() - Pose3::FromPose2(kA).translation()).norm(), 1e-9);
    const auto estimate = (*localizer)->Estimate();
    ASSERT_TRUE(estimate && estimate->T_map_base_3d);
    if (name == "vo") {
      // The base pose at B (the dense peer is made for the small steps of
      // 30 Hz frames, not this 0.16 m gap, and is not checked here).
      ExpectPoseNear(*estimate->T_map_base_3d, Pose3::FromPose2(kB), kToleranceM, kToleranceDeg);
      EXPECT_GT(run->diagnostics[2].inliers, 60);
      EXPECT_EQ(run->diagnostics[1].features, 0);
      ASSERT_NE((*localizer)->LastFeatures(), nullptr);
      EXPECT_FALSE((*localizer)->LastFeatures()->marks.empty());
    }
  }
}

// Frames A and B 0.1 s apart, then a blank one 0.1 s later: held at B, or
// coasted on to B * (A^-1 B), the last tracked step once more.
TEST_F(RgbdVoSimTest, AFailedFrameHoldsOrCoasts) {
  SensorLog log = ThreeFrameLog(frames_, settings_);
  SensorLog reordered;
  reordered.has_camera = true;
  reordered.camera = log.camera;
  reordered.extrinsics = log.extrinsics;
  RgbdFrame a = std::get<RgbdFrame>(log[0]), blank = std::get<RgbdFrame>(log[1]), b = std::get<RgbdFrame>(log[2]);
  b.stamp = b.depth_stamp = 1'100'000'000;
  blank.stamp = blank.depth_stamp = 1'200'000'000;
  reordered.Add(a);
  reordered.Add(b);
  reordered.Add(blank);
  const LocalizerRegistry registry = MakeDefaultRegistry();
  for (const std::string policy : {"hold", "coast"}) {
    SCOPED_TRACE(policy);
    auto factory = registry.MakeFactory("vo");
    ASSERT_TRUE(factory.ok());
    ASSERT_TRUE((*factory)->Parameters()[0].SetFromText("on_failure", policy).ok());
    auto localizer = (*factory)->Create(nullptr, 1);
    ASSERT_TRUE(localizer.ok());
    auto run = RunLocalizer(reordered, **localizer, InitialPose::At(kA));
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    ASSERT_EQ(run->diagnostics.size(), 3u);
    EXPECT_TRUE(run->diagnostics[1].updated);
    EXPECT_TRUE(run->diagnostics[2].tracking_failed);
    const auto estimate = (*localizer)->Estimate();
    ASSERT_TRUE(estimate && estimate->T_map_base_3d);
    const Pose3 at_b = Pose3::FromPose2(kB);
    const Pose3 want = policy == "hold" ? at_b : at_b * (Pose3::FromPose2(kA).Inverse() * at_b);
    ExpectPoseNear(*estimate->T_map_base_3d, want, 2 * kToleranceM, 2 * kToleranceDeg);
  }
}

TEST(VoPipeline, ALogWithoutACameraIsAnError) {
  SensorLog log;
  const LocalizerRegistry registry = MakeDefaultRegistry();
  auto factory = registry.MakeFactory("vo");
  ASSERT_TRUE(factory.ok());
  auto localizer = (*factory)->Create(nullptr, 1);
  ASSERT_TRUE(localizer.ok());
  auto run = RunLocalizer(log, **localizer, InitialPose::At(Pose2()));
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.status().message().find("no camera"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
