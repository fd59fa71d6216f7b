// The keyframe library builder on a simulated log (the fast-textureless
// preset's loop with textured walls, 20 s, camera at 3 Hz): keyframes are the frames the rule of
// section 4 picks, computed here from the true poses by hand; each carries
// a GIST, ORB features and images that decode; and the 3-D points of its
// keypoints lie on the simulated walls, which checks the pinhole
// back-projection and the chain of frames (T_map_base * T_base_camera) end
// to end against geometry the builder never sees.

#include "engine/vision/keyframe_builder.h"
#include "engine/vision/keyframe_pnp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string PresetPath(const std::string& preset) {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return std::string(src != nullptr && *src != '\0' ? src : LOCSTUDIO_TEST_SOURCE_DIR) + "/projects/" + preset +
         "/scenario.yaml";
}

double DistanceToSegment(const Eigen::Vector2d& p, const WallSegment& w) {
  const Eigen::Vector2d ab = w.b - w.a;
  const double t = std::clamp((p - w.a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (w.a + t * ab - p).norm();
}

double DistanceToWalls(const Eigen::Vector2d& p, const std::vector<WallSegment>& walls) {
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& w : walls) best = std::min(best, DistanceToSegment(p, w));
  return best;
}

// The fast-textureless preset's loop with textured walls and the camera
// at 3 Hz: its plain walls give ORB a handful of corners a frame (none on
// many); textured walls give it a few hundred, all on the walls.
Expected<Scenario> TexturedLoop(double duration_s) {
  auto scenario = LoadScenarioFile(PresetPath("fast-textureless"));
  if (!scenario.ok()) return scenario.status();
  scenario->settings.duration_s = duration_s;
  scenario->world.appearance = "textured";
  for (WallSegment& w : scenario->walls) w.appearance.clear();
  scenario->camera.enabled = true;
  scenario->camera.rate_hz = 3.0;
  return scenario;
}

class KeyframeBuilderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto scenario = TexturedLoop(20.0);
    ASSERT_TRUE(scenario.ok()) << scenario.status().message();
    auto sim = Simulate(*scenario);
    ASSERT_TRUE(sim.ok()) << sim.status().message();
    sim_ = std::make_shared<SimulationResult>(std::move(*sim));
    log_ = InMemoryLogSource(std::shared_ptr<const SensorLog>(sim_, &sim_->log));
    truth_ = std::make_shared<Trajectory>();
    sim_->log.ForEach<GroundTruthPose>([](const GroundTruthPose& p) { truth_->Add(p.stamp, p.T_world_base); });
  }
  static void TearDownTestSuite() {
    log_.reset();
    truth_.reset();
    sim_.reset();
  }

  static inline std::shared_ptr<SimulationResult> sim_;
  static inline std::shared_ptr<const LogSource> log_;
  static inline std::shared_ptr<Trajectory> truth_;
};

TEST(KeyframeRule, AKeyframeOnDistanceOrTurnOrTime) {
  const KeyframeBuilderConfig c;  // 0.5 m, 15 deg, 1 s
  const Pose3 start;
  const Timestamp t0 = 0;
  const Timestamp half_s = 500'000'000;
  EXPECT_FALSE(IsKeyframe(start, t0, Pose3::FromPose2(Pose2(0.4, 0.2, 0.2)), half_s, c));
  EXPECT_TRUE(IsKeyframe(start, t0, Pose3::FromPose2(Pose2(0.5, 0.0, 0.0)), half_s, c));
  EXPECT_TRUE(IsKeyframe(start, t0, Pose3::FromPose2(Pose2(0.0, 0.0, 15.1 * kPi / 180.0)), half_s, c));
  EXPECT_TRUE(IsKeyframe(start, t0, start, 2 * half_s, c));
  EXPECT_FALSE(IsKeyframe(start, t0, start, 2 * half_s - 1, c));
}

TEST_F(KeyframeBuilderTest, KeyframesAreTheFramesTheRulePicks) {
  ASSERT_NE(log_, nullptr);
  const KeyframeBuilderConfig config;
  auto result = BuildKeyframeLibrary(*log_, *truth_, config);
  ASSERT_TRUE(result.ok()) << result.status().message();
  // The selection worked out here from the true poses, frame by frame.
  std::vector<Timestamp> expected;
  std::optional<StampedPose> last;
  std::size_t frames = 0;
  sim_->log.ForEach<RgbdFrame>([&](const RgbdFrame& f) {
    ++frames;
    const std::optional<Pose3> T = truth_->At(f.stamp);
    if (!T) return;
    bool take = !last;
    if (last) {
      const double moved_m = (T->translation() - last->pose.translation()).norm();
      const double turned_deg = std::abs(std::remainder(T->Yaw() - last->pose.Yaw(), 2 * kPi)) * 180.0 / kPi;
      const double elapsed_s = static_cast<double>(f.stamp - last->stamp) * 1e-9;
      take = moved_m >= 0.5 || turned_deg >= 15.0 || elapsed_s >= 1.0;
    }
    if (take) {
      expected.push_back(f.stamp);
      last = StampedPose{f.stamp, *T};
    }
  });
  std::vector<Timestamp> got;
  for (const Keyframe& k : result->keyframes) got.push_back(k.stamp);
  EXPECT_EQ(result->frames, frames);
  EXPECT_EQ(got, expected);
  // At 1.2 m/s and 3 Hz the robot moves 0.4 m a frame: mostly every second frame.
  EXPECT_GT(got.size(), frames / 3);
  EXPECT_LT(got.size(), frames);
  std::printf("keyframes: %zu of %zu frames, %zu points\n", got.size(), frames, result->points);
}

TEST_F(KeyframeBuilderTest, EachKeyframeHasGistFeaturesAndImages) {
  ASSERT_NE(log_, nullptr);
  auto result = BuildKeyframeLibrary(*log_, *truth_, {});
  ASSERT_TRUE(result.ok()) << result.status().message();
  ASSERT_FALSE(result->keyframes.empty());
  for (const Keyframe& k : result->keyframes) {
    SCOPED_TRACE("keyframe " + std::to_string(k.id));
    EXPECT_TRUE(k.Validate().ok()) << k.Validate().message();
    EXPECT_EQ(k.gist.size(), 960u);
    EXPECT_GT(k.keypoints.size(), 10u);
    EXPECT_LE(k.keypoints.size(), 500u);
    EXPECT_EQ(k.descriptors.size(), k.keypoints.size());
    auto rgb = DecodeRgb(k);
    auto depth = DecodeDepth(k);
    ASSERT_TRUE(rgb.ok() && depth.ok());
    EXPECT_EQ(rgb->width, k.camera.width);
    EXPECT_EQ(rgb->channels, 3);
    EXPECT_EQ(depth->type, PixelType::kU16);
  }
}

TEST(GreyLevelStd, FlatImagesHaveNoneAHalfBlackHalfWhiteOneHalfTheRange) {
  Image flat{8, 8, 3, PixelType::kU8, std::vector<std::uint8_t>(8 * 8 * 3, 200)};
  EXPECT_EQ(GreyLevelStd(flat), 0.0);
  Image halves = flat;  // columns 0-3 black, 4-7 white; sampled at x = 0 and 4
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      for (int c = 0; c < 3; ++c) halves.data[(y * 8 + x) * 3 + c] = x < 4 ? 0 : 255;
    }
  }
  EXPECT_DOUBLE_EQ(GreyLevelStd(halves), 127.5);
  EXPECT_EQ(GreyLevelStd(Image{}), 0.0);
  Image depth{8, 8, 1, PixelType::kU16, std::vector<std::uint8_t>(8 * 8 * 2, 7)};
  EXPECT_EQ(GreyLevelStd(depth), 0.0);  // not an 8-bit image
}

// The lens covered for 3 s of the run: the frames due then are blind and
// no keyframes; the first frame that sees again is one (3 s since the
// last), and every keyframe has features.
TEST(KeyframeBuilderCovered, BlindFramesAreNoKeyframesTheNextSeeingFrameIs) {
  auto scenario = TexturedLoop(12.0);
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  scenario->camera_covers = {{5.0, 3.0}};
  auto sim = Simulate(*scenario);
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  auto log = InMemoryLogSource(std::shared_ptr<const SensorLog>(&sim->log, [](const SensorLog*) {}));
  Trajectory truth;
  sim->log.ForEach<GroundTruthPose>([&](const GroundTruthPose& p) { truth.Add(p.stamp, p.T_world_base); });
  auto result = BuildKeyframeLibrary(*log, truth, {});
  ASSERT_TRUE(result.ok()) << result.status().message();
  // 3 Hz over the 3 s cover: 9 black frames, every one due (1.2 m/s moves
  // the base 0.4 m a frame; since the last keyframe, 0.5 m or 1 s passes
  // by the second frame at most, and nothing resets it while blind).
  EXPECT_GE(result->frames_blind, 8u);
  EXPECT_LE(result->frames_blind, 9u);
  std::optional<Timestamp> first_after;
  for (const Keyframe& k : result->keyframes) {
    const double t = StampToSeconds(k.stamp);
    EXPECT_FALSE(t >= 5.0 && t < 8.0) << "a keyframe under the cover at " << t << " s";
    EXPECT_GT(k.keypoints.size(), 10u) << t;
    if (t >= 8.0 && !first_after) first_after = k.stamp;
  }
  std::optional<Timestamp> first_seeing;
  sim->log.ForEach<RgbdFrame>([&](const RgbdFrame& f) {
    if (!first_seeing && StampToSeconds(f.stamp) >= 8.0) first_seeing = f.stamp;
  });
  ASSERT_TRUE(first_after && first_seeing);
  EXPECT_EQ(*first_after, *first_seeing);
}

// Share of the library's 3-D points within 0.1 m (plus one cell of the
// world grid, which the rendered walls are not aligned to) of a wall.
double ShareOnWalls(const KeyframeLibraryResult& r, const std::vector<WallSegment>& walls, double cell_m,
                    std::size_t* points) {
  std::size_t near = 0;
  *points = 0;
  for (const Keyframe& k : r.keyframes) {
    for (const auto& p : k.points_map) {
      if (!p) continue;
      ++*points;
      if (DistanceToWalls(p->head<2>(), walls) <= 0.1 + cell_m) ++near;
    }
  }
  return *points == 0 ? 0.0 : static_cast<double>(near) / static_cast<double>(*points);
}

TEST_F(KeyframeBuilderTest, BackProjectedPointsLieOnTheWalls) {
  ASSERT_NE(log_, nullptr);
  ASSERT_FALSE(sim_->walls.empty());
  for (KeypointDetector detector : {KeypointDetector::kOrb, KeypointDetector::kGftt}) {
    KeyframeBuilderConfig config;
    config.orb_detector = detector;
    auto result = BuildKeyframeLibrary(*log_, *truth_, config);
    ASSERT_TRUE(result.ok()) << result.status().message();
    std::size_t points = 0;
    const double share = ShareOnWalls(*result, sim_->walls, sim_->world_grid.resolution(), &points);
    std::printf("%s: %zu points, %.1f %% within 0.1 m of a wall\n", detector == KeypointDetector::kOrb ? "orb" : "gftt",
                points, 100.0 * share);
    EXPECT_EQ(points, result->points);
    EXPECT_GT(points, 100u);
    EXPECT_GE(share, 0.9);
  }
}

// The preset as it is, plain walls: ORB finds few corners, most where a
// wall's edge stands against the corridor behind it. Those sit on a depth
// step and get no 3-D point (depth_edge_px); measured, the share on the
// walls goes from 90.3 % (145 points) without the check to 100 % (72).
TEST(KeyframeBuilderPlainWalls, CornersOnADepthStepGetNoPoint) {
  auto scenario = LoadScenarioFile(PresetPath("fast-textureless"));
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  scenario->settings.duration_s = 20.0;
  scenario->camera.enabled = true;
  scenario->camera.rate_hz = 3.0;
  auto sim = Simulate(*scenario);
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  auto log = InMemoryLogSource(std::shared_ptr<const SensorLog>(&sim->log, [](const SensorLog*) {}));
  Trajectory truth;
  sim->log.ForEach<GroundTruthPose>([&](const GroundTruthPose& p) { truth.Add(p.stamp, p.T_world_base); });
  std::size_t checked_points = 0, unchecked_points = 0;
  KeyframeBuilderConfig unchecked;
  unchecked.depth_edge_px = 0;
  auto with = BuildKeyframeLibrary(*log, truth, KeyframeBuilderConfig{});
  auto without = BuildKeyframeLibrary(*log, truth, unchecked);
  ASSERT_TRUE(with.ok() && without.ok());
  const double checked = ShareOnWalls(*with, sim->walls, sim->world_grid.resolution(), &checked_points);
  const double all = ShareOnWalls(*without, sim->walls, sim->world_grid.resolution(), &unchecked_points);
  std::printf("plain walls, orb: %zu points, %.1f %% on the walls; without the depth-step check %zu, %.1f %%\n",
              checked_points, 100.0 * checked, unchecked_points, 100.0 * all);
  EXPECT_GT(checked_points, 20u);
  EXPECT_LT(checked_points, unchecked_points);
  EXPECT_GE(checked, 0.98);
  EXPECT_LT(all, checked);
}

TEST_F(KeyframeBuilderTest, AWrongCameraMountMovesThePointsOffTheWalls) {
  // The same check with the camera frame's rotation left out: it must fail,
  // or the test above would prove nothing about the frames.
  ASSERT_NE(log_, nullptr);
  auto result = BuildKeyframeLibrary(*log_, *truth_, {});
  ASSERT_TRUE(result.ok()) << result.status().message();
  for (Keyframe& k : result->keyframes) {
    const Pose3 wrong = k.T_map_base;  // camera taken as the base frame
    for (std::size_t i = 0; i < k.points_map.size(); ++i) {
      if (k.points_map[i]) k.points_map[i] = wrong * (k.T_map_camera().Inverse() * *k.points_map[i]);
    }
  }
  std::size_t points = 0;
  EXPECT_LT(ShareOnWalls(*result, sim_->walls, sim_->world_grid.resolution(), &points), 0.5);
}

TEST_F(KeyframeBuilderTest, UnknownCameraSensorIsAnError) {
  ASSERT_NE(log_, nullptr);
  KeyframeBuilderConfig config;
  config.camera_sensor = "kinect";
  auto result = BuildKeyframeLibrary(*log_, *truth_, config);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("'kinect'"), std::string::npos) << result.status().message();
}

TEST_F(KeyframeBuilderTest, CancelStops) {
  ASSERT_NE(log_, nullptr);
  CancelToken cancel;
  cancel.Cancel();
  auto result = BuildKeyframeLibrary(*log_, *truth_, {}, {}, &cancel);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kCancelled);
}

// Sec. 5.3's refinement on the library itself: each keyframe's image as the
// query against the keyframe before it (0.5 m or 15 degrees back, much of
// the same wall in view) recovers the query's true pose by PnP with more
// than 12 inliers; against a keyframe of another place it keeps that
// keyframe's pose; and above the inlier rule nothing is refined.
TEST_F(KeyframeBuilderTest, PnpAgainstTheKeyframeBeforeRecoversTheQueryPose) {
  ASSERT_NE(log_, nullptr);
  auto result = BuildKeyframeLibrary(*log_, *truth_, {});
  ASSERT_TRUE(result.ok()) << result.status().message();
  const std::vector<Keyframe>& kfs = result->keyframes;
  ASSERT_GT(kfs.size(), 10u);
  std::vector<double> errors;
  double worst_deg = 0.0;
  for (std::size_t j = 1; j < kfs.size(); ++j) {
    auto rgb = DecodeRgb(kfs[j]);
    ASSERT_TRUE(rgb.ok());
    const OrbFeatures query = DetectOrbFeatures(*rgb, KeyframeBuilderConfig{});
    auto r = RefineAgainstKeyframe(query, kfs[j].camera, kfs[j].T_base_camera, kfs[j - 1], KeyframePnpConfig{});
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    if (!r->refined) {
      EXPECT_EQ(r->T_map_base.translation(), kfs[j - 1].T_map_base.translation()) << "the rough pose";
      continue;
    }
    EXPECT_GT(r->inliers, 12);
    errors.push_back((r->T_map_base.translation() - kfs[j].T_map_base.translation()).head<2>().norm());
    worst_deg = std::max(worst_deg, (r->T_map_base.Inverse() * kfs[j].T_map_base).RotationAngle() * 180.0 / kPi);
  }
  std::sort(errors.begin(), errors.end());
  ASSERT_FALSE(errors.empty());
  std::printf("PnP refined %zu of %zu queries: position error median %.3f m, max %.3f m; rotation max %.2f deg\n",
              errors.size(), kfs.size() - 1, errors[errors.size() / 2], errors.back(), worst_deg);
  // Measured: 27 of 39 refined (the others are turns, where little of the
  // wall stays in view), median 0.031 m, max 0.135 m, 2.8 deg (the
  // keyframes' points carry the simulated depth noise).
  EXPECT_GE(errors.size(), (kfs.size() - 1) * 3 / 5);
  EXPECT_LT(errors[errors.size() / 2], 0.05);
  EXPECT_LT(errors.back(), 0.25);
  EXPECT_LT(worst_deg, 5.0);

  // Another place: the query from the middle of the run against the first keyframe.
  auto far_rgb = DecodeRgb(kfs[kfs.size() / 2]);
  ASSERT_TRUE(far_rgb.ok());
  auto far = RefineAgainstKeyframe(DetectOrbFeatures(*far_rgb, KeyframeBuilderConfig{}), kfs[0].camera,
                                   kfs[0].T_base_camera, kfs[0], KeyframePnpConfig{});
  ASSERT_TRUE(far.ok());
  std::printf("another place: %d matches, %d inliers\n", far->matches, far->inliers);
  EXPECT_FALSE(far->refined);
  EXPECT_EQ(far->T_map_base.translation(), kfs[0].T_map_base.translation());

  // The rule: with min_inliers above the matches nothing is refined.
  auto rgb = DecodeRgb(kfs[1]);
  ASSERT_TRUE(rgb.ok());
  KeyframePnpConfig strict;
  strict.min_inliers = 10000;
  auto none = RefineAgainstKeyframe(DetectOrbFeatures(*rgb, KeyframeBuilderConfig{}), kfs[1].camera,
                                    kfs[1].T_base_camera, kfs[0], strict);
  ASSERT_TRUE(none.ok());
  EXPECT_GT(none->matches, 12);
  EXPECT_FALSE(none->refined);
  EXPECT_EQ(none->inliers, 0);
}

}  // namespace
}  // namespace locstudio
