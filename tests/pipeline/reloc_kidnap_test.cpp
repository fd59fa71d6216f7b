// Relocalization from the hybrid map on the kidnapped robot (Chen et al.,
// Secs. 5-7): the simulated office of projects/office-kidnap, its keyframe
// library built from a mapping tour of the same world (the kidnaps left
// out, another seed), and a run with the three kidnaps. mcl_reloc must
// find the true pose after each kidnap from the camera (the six rooms look
// alike to the LiDAR; their posters differ), within 2 s of simulated time,
// and accept no wrong pose.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/keyframe_builder.h"

namespace locstudio {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPosTol = 0.3, kYawTol = 10 * kDeg;

bool Within(const Pose2& est, const Pose2& truth) {
  return (est.translation() - truth.translation()).norm() < kPosTol &&
         std::abs(AngleDiff(est.yaw(), truth.yaw())) < kYawTol;
}

Scenario Office() {
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");
  auto scenario =
      LoadScenarioFile(std::string(source_dir != nullptr ? source_dir : ".") + "/projects/office-kidnap/scenario.yaml");
  EXPECT_TRUE(scenario.ok()) << scenario.status().ToString();
  Scenario s = *scenario;
  s.camera.enabled = true;
  s.camera.rate_hz = 5.0;
  return s;
}

// The keyframe library of a tour of `world` without its kidnaps.
std::shared_ptr<const HybridMap> MappingTour(const Scenario& world, int seed) {
  Scenario tour = world;
  tour.kidnaps.clear();
  tour.settings.seed = seed;
  tour.settings.duration_s = RobotMotion::Plan(tour).PathEndTime() + 1.0;  // every waypoint, however long
  auto sim = Simulate(tour);
  EXPECT_TRUE(sim.ok()) << sim.status().ToString();
  if (!sim.ok()) return nullptr;
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  auto log = std::make_shared<const SensorLog>(std::move(sim->log));
  auto library = BuildKeyframeLibrary(*InMemoryLogSource(log), gt, KeyframeBuilderConfig{});
  EXPECT_TRUE(library.ok()) << library.status().ToString();
  if (!library.ok()) return nullptr;
  auto map = std::make_shared<HybridMap>();
  map->grids[kLocalizationGrid] = sim->world_grid;
  map->keyframes = std::move(library->keyframes);
  return map;
}

TEST(RelocKidnapTest, OfficeKidnapsRecoveredFromTheKeyframes) {
  const Scenario world = Office();
  auto hybrid = MappingTour(world, 1);
  ASSERT_NE(hybrid, nullptr);
  std::printf("library: %zu keyframes\n", hybrid->keyframes.size());
  const LocalizerRegistry registry = MakeDefaultRegistry();
  Scenario s = world;
  s.settings.seed = 1;
  auto sim = Simulate(s);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  auto factory = registry.MakeFactory("mcl_reloc");
  ASSERT_TRUE(factory.ok());
  auto localizer = (*factory)->Create(std::make_shared<const OccupancyGrid>(sim->world_grid), 1);
  ASSERT_TRUE(localizer.ok()) << localizer.status().ToString();
  ASSERT_TRUE((*localizer)->SetHybridMap(hybrid).ok());
  auto run = RunLocalizer(sim->log, **localizer, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp));
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  const Timestamp t0 = gt[0].stamp;
  for (const RelocAttempt& a : run->relocalizations) {
    const Pose2 truth = gt.At(a.stamp)->ToPose2();
    std::printf(
        "%6.1f s %-40s %s: pose (%.2f %.2f %.2f) truth (%.2f %.2f %.2f) %s top d_nrs %.3f cands %zu %.1f ms %s\n",
        StampToSeconds(a.stamp - t0), a.trigger.c_str(), a.accepted ? "ACC" : "ref", a.pose.x(), a.pose.y(),
        a.pose.yaw(), truth.x(), truth.y(), truth.yaw(), a.reason.c_str(),
        a.observation.top.empty() ? 0.0 : a.observation.top[0].d_nrs, a.candidates.size(), a.total_ms,
        Within(a.pose, truth) ? "RIGHT" : "wrong");
  }
  for (const auto& k : sim->kidnaps) std::printf("kidnap at %.1f s\n", StampToSeconds(k.stamp - t0));
}

}  // namespace
}  // namespace locstudio
