// Accuracy of relocalization poses on a run without kidnapping (Chen et
// al., "A Study of Sensor-Fusion Mechanism for Mobile Robot Global
// Localization", Sec. 7.3, Fig. 17: an A-RMSE of 0.113 m against the
// tracker). The office of projects/office-kidnap: its keyframe library
// from the whole mapping tour (camera at 5 Hz, the default keyframe rule),
// then a drive over the first 80 s of the same route with its own sensor
// noise (another seed, the same posters) and the camera at 7 Hz, so that no query frame is a keyframe's (a frame within
// 20 ms of a keyframe's stamp is skipped). Every ~2 s the relocalizer observes the frame and attempts a relocalization
// as if the tracker were lost (current = nullptr) with the latest scan; the accepted poses are compared with (a) the
// ground truth and (b) the MCL tracker's pose at the frame's stamp (mcl over the same log from the true start).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/format.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/reloc/relocalizer.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/keyframe_builder.h"
#include "tests/pipeline/tour_library.h"

namespace locstudio {
namespace {

// The tour and the drive see the same posters (world.texture_seed) with
// their own sensor noise (their seeds), as a mapping run and a later run
// of the same office would.
constexpr int kTextureSeed = 1, kTourSeed = 1001, kDriveSeed = 1;

Scenario Office(double camera_hz, int seed) {
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");
  auto scenario =
      LoadScenarioFile(std::string(source_dir != nullptr ? source_dir : ".") + "/projects/office-kidnap/scenario.yaml");
  EXPECT_TRUE(scenario.ok()) << scenario.status().ToString();
  Scenario s = *scenario;
  s.kidnaps.clear();
  s.settings.seed = seed;
  s.world.texture_seed = kTextureSeed;
  s.camera.enabled = true;
  s.camera.rate_hz = camera_hz;
  return s;
}

std::shared_ptr<const HybridMap> MappingTour() { return testing::TourLibrary(Office(5.0, kTourSeed)); }

bool NearKeyframe(const HybridMap& map, Timestamp t) {
  return std::any_of(map.keyframes.begin(), map.keyframes.end(),
                     [&](const Keyframe& kf) { return std::abs(StampToSeconds(kf.stamp - t)) < 0.02; });
}

struct Errors {
  double sum_sq_m = 0.0, sum_sq_yaw = 0.0, max_m = 0.0;
  int n = 0;
  void Add(const Pose2& est, const Pose2& ref) {
    const double d = (est.translation() - ref.translation()).norm();
    const double dyaw = AngleDiff(est.yaw(), ref.yaw());
    sum_sq_m += d * d, sum_sq_yaw += dyaw * dyaw, max_m = std::max(max_m, d), ++n;
  }
  double Rmse() const { return n > 0 ? std::sqrt(sum_sq_m / n) : 0.0; }
  double RmseYawDeg() const { return n > 0 ? std::sqrt(sum_sq_yaw / n) * 180.0 / M_PI : 0.0; }
};

TEST(RelocAccuracyTest, RelocalizedPosesMatchTruthAndTrackerOnTheOfficeTour) {
  auto hybrid = MappingTour();
  ASSERT_NE(hybrid, nullptr);
  Scenario drive = Office(7.0, kDriveSeed);
  drive.settings.duration_s = 80.0;
  auto sim = Simulate(drive);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  const CameraInfo camera = sim->log.camera;
  const auto T_base_camera = sim->log.ExtrinsicsOf("camera", "camera");
  ASSERT_TRUE(T_base_camera.ok());

  // The tracker over the same log.
  const auto grid = std::make_shared<const OccupancyGrid>(sim->world_grid);
  auto factory = MakeDefaultRegistry().MakeFactory("mcl");
  ASSERT_TRUE(factory.ok());
  auto mcl = (*factory)->Create(grid, 1);
  ASSERT_TRUE(mcl.ok()) << mcl.status().ToString();
  auto run = RunLocalizer(sim->log, **mcl, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp));
  ASSERT_TRUE(run.ok()) << run.status().ToString();

  auto reloc = Relocalizer::Create(hybrid, grid, RelocalizerConfig{});
  ASSERT_TRUE(reloc.ok()) << reloc.status().ToString();
  std::optional<LaserScan> scan;
  std::optional<Timestamp> last;
  Errors vs_truth, vs_tracker;
  int attempts = 0;
  std::optional<Image> last_rgb;
  for (const SensorEvent& event : sim->log) {
    if (const auto* s = std::get_if<LaserScan>(&event)) scan = *s;
    const auto* frame = std::get_if<RgbdFrame>(&event);
    if (frame == nullptr || !scan || (last && StampToSeconds(frame->stamp - *last) < 2.0)) continue;
    if (NearKeyframe(*hybrid, frame->stamp)) continue;
    last = frame->stamp;
    auto rgb = frame->Rgb();
    ASSERT_TRUE(rgb.ok());
    last_rgb = **rgb;
    auto obs = (*reloc)->Observe(**rgb, frame->stamp);
    ASSERT_TRUE(obs.ok()) << obs.status().ToString();
    const RelocAttempt a = (*reloc)->Attempt(*obs, **rgb, camera, *T_base_camera, *scan, nullptr, "accuracy");
    ++attempts;
    const Pose2 truth = gt.At(frame->stamp)->ToPose2();
    const auto tracked = run->trajectory.At(frame->stamp);
    std::printf("%6.1f s %s pose (%.2f %.2f %.2f) truth (%.2f %.2f %.2f) err %.3f m %s\n",
                StampToSeconds(frame->stamp - gt[0].stamp), a.accepted ? "ACC" : "ref", a.pose.x(), a.pose.y(),
                a.pose.yaw(), truth.x(), truth.y(), truth.yaw(), (a.pose.translation() - truth.translation()).norm(),
                a.reason.c_str());
    if (!a.accepted) continue;
    vs_truth.Add(a.pose, truth);
    if (tracked) vs_tracker.Add(a.pose, tracked->ToPose2());
  }
  const double share = attempts > 0 ? static_cast<double>(vs_truth.n) / attempts : 0.0;
  std::printf(
      "library %zu keyframes; %d attempts, %d accepted (%.0f %%)\n"
      "A-RMSE vs truth %.3f m (yaw %.2f deg, max %.3f m); vs the MCL tracker %.3f m (yaw %.2f deg) over %d\n",
      hybrid->keyframes.size(), attempts, vs_truth.n, 100.0 * share, vs_truth.Rmse(), vs_truth.RmseYawDeg(),
      vs_truth.max_m, vs_tracker.Rmse(), vs_tracker.RmseYawDeg(), vs_tracker.n);
  // Measured: 40 attempts, 40 accepted; 0.023 m against the truth
  // (max 0.054 m), 0.024 m against the tracker (before the tie rule of
  // relocalizer.h, one attempt took a look-alike room 16 m away: 2.56 m).
  // The paper's 0.113 m, our aim 0.10 m; the bounds sit above what we
  // measured.
  // A covered lens (the simulator's: level 4 everywhere) is blind: nothing
  // retrieved, and the run of stable places starts again after it.
  ASSERT_TRUE(last_rgb.has_value());
  Image covered = *last_rgb;
  std::fill(covered.data.begin(), covered.data.end(), std::uint8_t{4});
  auto blind = (*reloc)->Observe(covered, gt[gt.size() - 1].stamp);
  ASSERT_TRUE(blind.ok());
  EXPECT_TRUE(blind->blind);
  EXPECT_TRUE(blind->top.empty());
  EXPECT_EQ(blind->stable_observations, 0);
  auto seeing = (*reloc)->Observe(*last_rgb, gt[gt.size() - 1].stamp);
  ASSERT_TRUE(seeing.ok());
  EXPECT_FALSE(seeing->blind);
  EXPECT_GT(seeing->image_std, 20.0) << "a textured office frame";
  EXPECT_EQ(seeing->stable_observations, 1);
  EXPECT_GE(attempts, 35);
  EXPECT_GE(share, 0.9);
  EXPECT_LE(vs_truth.Rmse(), 0.06);
  EXPECT_LE(vs_truth.max_m, 0.2);
  EXPECT_LE(vs_tracker.Rmse(), 0.08);
}

}  // namespace
}  // namespace locstudio
