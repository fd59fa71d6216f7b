// Relocalization from the hybrid map on the kidnapped robot (Chen et al.,
// Secs. 5-7): the simulated office of projects/office-kidnap, its keyframe
// library built from a mapping tour of the same world (the kidnaps left
// out, another seed for the noise, the same posters), and a run with the
// three kidnaps. mcl_reloc must
// find the true pose after each kidnap from the camera (the six rooms look
// alike to the LiDAR; their posters differ), within 2 s of simulated time,
// and accept no wrong pose. Then the long featureless corridor, where only
// a pose the LiDAR pins may be accepted (the pinned-pose rule).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/config_io.h"
#include "engine/eval/kidnap_eval.h"
#include "engine/io/format.h"
#include "engine/mcl/particle_set.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/keyframe_builder.h"
#include "tests/pipeline/tour_library.h"

namespace locstudio {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPosTol = 0.3, kYawTol = 10 * kDeg;

bool Within(const Pose2& est, const Pose2& truth) {
  return (est.translation() - truth.translation()).norm() < kPosTol &&
         std::abs(AngleDiff(est.yaw(), truth.yaw())) < kYawTol;
}

// LOCSTUDIO_RELOC_SEEDS runs more seeds (FirstSeed() on), LOCSTUDIO_RELOC_FIRST_SEED
// starts elsewhere: seed s of `report --seeds` is the world of FirstSeed() = s.
int EnvInt(const char* name, int fallback) {
  const char* n = std::getenv(name);
  return n != nullptr && *n != '\0' ? std::max(1, std::atoi(n)) : fallback;
}
int Seeds() { return EnvInt("LOCSTUDIO_RELOC_SEEDS", 1); }
int FirstSeed() { return EnvInt("LOCSTUDIO_RELOC_FIRST_SEED", 1); }

Scenario Office() {
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");
  auto scenario =
      LoadScenarioFile(std::string(source_dir != nullptr ? source_dir : ".") + "/projects/office-kidnap/scenario.yaml");
  EXPECT_TRUE(scenario.ok()) << scenario.status().ToString();
  Scenario s = *scenario;
  s.camera.enabled = true;
  s.camera.rate_hz = 5.0;
  s.world.texture_seed = FirstSeed();  // the same posters for the tour and every run
  return s;
}

// The keyframe library of a tour of `world` without its kidnaps.
std::shared_ptr<const HybridMap> MappingTour(const Scenario& world, int seed) {
  Scenario tour = world;
  tour.kidnaps.clear();
  tour.settings.seed = seed;
  return testing::TourLibrary(tour);
}

struct Method {
  const char* pipeline;
  std::vector<std::string> overrides;
};

// nav2-style AMCL with random-particle injection, as tests/pipeline/kidnap_test.cpp tunes it.
const std::vector<std::string> kAmclRecovery = {"amcl.recovery_alpha_slow=0.001",
                                                "amcl.recovery_alpha_fast=0.1",
                                                "amcl.laser_model_type=likelihood_field_prob",
                                                "amcl.alpha1=0.05",
                                                "amcl.alpha2=0.05",
                                                "amcl.alpha3=0.05",
                                                "amcl.alpha4=0.05"};

struct Outcome {
  KidnapEvaluation eval;
  std::vector<RelocAttempt> attempts;
};

Outcome RunMethod(const Method& m, const SimulationResult& sim, const Trajectory& gt,
                  const std::shared_ptr<const HybridMap>& hybrid, std::uint64_t seed) {
  const LocalizerRegistry registry = MakeDefaultRegistry();
  auto factory = registry.MakeFactory(m.pipeline);
  EXPECT_TRUE(factory.ok());
  std::vector<ConfigView> views = (*factory)->Parameters();
  for (const auto& o : m.overrides) EXPECT_TRUE(ApplyOverride(o, views).ok()) << o;
  auto localizer = (*factory)->Create(std::make_shared<const OccupancyGrid>(sim.world_grid), seed);
  EXPECT_TRUE(localizer.ok()) << localizer.status().ToString();
  EXPECT_TRUE((*localizer)->SetHybridMap(hybrid).ok());
  auto run = RunLocalizer(sim.log, **localizer, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp));
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  std::vector<Kidnap> kidnaps;
  for (const auto& k : sim.kidnaps) kidnaps.push_back({k.stamp, k.T_world_base_before, k.T_world_base_after});
  if (std::getenv("RELOC_DEBUG") != nullptr) {
    for (std::size_t i = 0; i < run->trajectory.size(); i += 20) {
      const auto& p = run->trajectory[i];
      const Pose2 e = p.pose.ToPose2(), t = gt.At(p.stamp)->ToPose2();
      std::printf("    %6.1f est %.2f %.2f %.2f truth %.2f %.2f %.2f spread %.2f reset %d\n",
                  StampToSeconds(p.stamp - gt[0].stamp), e.x(), e.y(), e.yaw(), t.x(), t.y(), t.yaw(),
                  run->diagnostics[i].spread_m, run->diagnostics[i].reset ? 1 : 0);
    }
  }
  std::vector<RelocEventRecord> attempts;
  for (const RelocAttempt& a : run->relocalizations) attempts.push_back({a.stamp, a.accepted, a.pose});
  return {EvaluateKidnaps(gt, run->trajectory, kidnaps, attempts), run->relocalizations};
}

TEST(RelocKidnapTest, OfficeKidnapsRecoveredFromTheKeyframes) {
  const Scenario world = Office();
  auto hybrid = MappingTour(world, FirstSeed() + 1000);
  ASSERT_NE(hybrid, nullptr);
  std::printf("library: %zu keyframes\n", hybrid->keyframes.size());
  std::vector<Method> methods = {{"mcl_reloc", {}}, {"fusion_amcl", kAmclRecovery}, {"amcl", kAmclRecovery}};
  if (std::getenv("LOCSTUDIO_RELOC_OURS_ONLY") != nullptr) methods.resize(1);
  std::vector<int> tp(methods.size(), 0), total(methods.size(), 0), false_relocs(methods.size(), 0),
      while_tracking(methods.size(), 0), attempts(methods.size(), 0);
  for (int seed = FirstSeed(); seed < FirstSeed() + Seeds(); ++seed) {
    Scenario s = world;
    s.settings.seed = seed;
    auto sim = Simulate(s);
    ASSERT_TRUE(sim.ok()) << sim.status().ToString();
    const Trajectory gt = GroundTruthTrajectory(sim->log);
    for (std::size_t i = 0; i < methods.size(); ++i) {
      const Outcome o = RunMethod(methods[i], *sim, gt, hybrid, static_cast<std::uint64_t>(seed + 1));
      for (const KidnapOutcome& k : o.eval.kidnaps) {
        std::printf("seed %d %-12s kidnap at %5.1f s: %s %.2f s\n", seed, methods[i].pipeline,
                    StampToSeconds(k.kidnap.stamp - gt[0].stamp), k.true_positive ? "TP" : "--", k.recovery_s);
      }
      tp[i] += o.eval.true_positives();
      total[i] += static_cast<int>(o.eval.kidnaps.size());
      false_relocs[i] += o.eval.false_relocalizations;
      while_tracking[i] += o.eval.triggers_while_tracking;
      attempts[i] += o.eval.attempts;
      for (const RelocAttempt& a : o.attempts) {
        const Pose2 truth = gt.At(a.stamp)->ToPose2();
        std::printf("  %6.1f s %-34s %s %s (%.1f ms)\n", StampToSeconds(a.stamp - gt[0].stamp), a.trigger.c_str(),
                    Within(a.pose, truth) ? "right" : "WRONG", a.reason.c_str(), a.total_ms);
      }
    }
  }
  for (std::size_t i = 0; i < methods.size(); ++i) {
    std::printf("%-12s recovered within 2 s: %d/%d, false relocalizations %d, attempts %d (%d while tracking)\n",
                methods[i].pipeline, tp[i], total[i], false_relocs[i], attempts[i], while_tracking[i]);
  }
  EXPECT_GE(tp[0], total[0] * 9 / 10);
  EXPECT_EQ(false_relocs[0], 0);
}

// The cloud an accepted pose re-initializes follows the evidence
// (engine/pipeline/reloc_localizer.h): the office's first kidnap (at 30 s)
// is recovered from a recognized view, and right after the acceptance the
// particles spread 0.05 m about its pose; with reloc.reinit_recognized_sigma
// set to the retrieved views' 0.15 m, three times that.
TEST(RelocKidnapTest, TheCloudAroundARecognizedViewIsTheTightOne) {
  const Scenario world = Office();
  auto hybrid = MappingTour(world, FirstSeed() + 1000);
  ASSERT_NE(hybrid, nullptr);
  Scenario s = world;
  s.settings.seed = FirstSeed();
  s.settings.duration_s = 34.0;
  s.kidnaps.resize(1);
  auto sim = Simulate(s);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  const auto log = InMemoryLogSource(std::shared_ptr<const SensorLog>(&sim->log, [](const SensorLog*) {}));
  const LocalizerRegistry registry = MakeDefaultRegistry();
  // The spread of the cloud right after the first accepted recognized view.
  const auto spread_after_recognized = [&](const std::vector<std::string>& overrides) -> double {
    auto factory = registry.MakeFactory("mcl_reloc");
    EXPECT_TRUE(factory.ok());
    std::vector<ConfigView> views = (*factory)->Parameters();
    for (const auto& o : overrides) EXPECT_TRUE(ApplyOverride(o, views).ok()) << o;
    auto localizer = (*factory)->Create(std::make_shared<const OccupancyGrid>(sim->world_grid), 2);
    EXPECT_TRUE(localizer.ok());
    Localizer& l = **localizer;
    auto stream = log->Open();
    EXPECT_TRUE(stream.ok());
    EXPECT_TRUE(l.SetHybridMap(hybrid).ok());
    EXPECT_TRUE(l.SetLogInfo((*stream)->info()).ok());
    EXPECT_TRUE(l.Reset(InitialPose::At(gt[0].pose.ToPose2())).ok());
    const std::vector<RelocAttempt>* attempts = l.RelocAttempts();
    if (attempts == nullptr) {
      ADD_FAILURE() << "mcl_reloc keeps no attempts";
      return 0.0;
    }
    std::size_t seen = 0;
    while (const SensorEvent* e = (*stream)->Next()) {
      l.Process(*e);
      for (; seen < attempts->size(); ++seen) {
        const RelocAttempt& a = (*attempts)[seen];
        if (!a.accepted || a.candidates.empty() || a.candidates.front().pnp_inliers < 40) continue;
        const PoseStatistics cloud = ComputeStatistics(l.Particles());
        EXPECT_LT((cloud.mean.translation() - a.pose.translation()).norm(), 0.05);
        EXPECT_LT((a.pose.translation() - gt.At(a.stamp)->ToPose2().translation()).norm(), 0.3);
        return cloud.spread_m;
      }
    }
    ADD_FAILURE() << "no recognized view accepted by 34 s";
    return 0.0;
  };
  const double tight = spread_after_recognized({});
  const double wide = spread_after_recognized({"reloc.reinit_recognized_sigma=0.15"});
  std::printf("cloud after a recognized view: %.3f m (0.05 m sigma), %.3f m (0.15 m)\n", tight, wide);
  // The largest of two axes' sample deviations, over the filter's particles.
  EXPECT_GT(tight, 0.04);
  EXPECT_LT(tight, 0.065);
  EXPECT_GT(wide, 0.12);
  EXPECT_LT(wide, 0.19);
}

// The pinned-pose rule (engine/reloc/relocalizer.h) on the first kidnap of
// projects/long-featureless-corridor-kidnap: at 25 s the robot is set down
// at x = 50 m, 30 m from the corridor's far end (x = 80 m), heading for it;
// the LiDAR (20 m) sees that end from x = 60 m on. The camera retrieves the
// right stretch of corridor before that, but nothing places the robot
// within it: with the rule, every accepted pose is right and none comes
// before the end is in the LiDAR's range; without it, poses are accepted
// on the keyframe's word alone before then.
TEST(RelocKidnapTest, AlongAFeaturelessCorridorOnlyAPoseTheLiDARPinsIsAccepted) {
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");
  auto scenario = LoadScenarioFile(std::string(source_dir != nullptr ? source_dir : ".") +
                                   "/projects/long-featureless-corridor-kidnap/scenario.yaml");
  ASSERT_TRUE(scenario.ok()) << scenario.status().ToString();
  Scenario world = *scenario;
  world.camera.rate_hz = 5.0;
  ASSERT_GE(world.kidnaps.size(), 1u);
  world.kidnaps.resize(1);
  auto hybrid = MappingTour(world, FirstSeed() + 1000);
  ASSERT_NE(hybrid, nullptr);
  Scenario s = world;
  s.settings.seed = FirstSeed();
  s.settings.duration_s = 48.0;
  auto sim = Simulate(s);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  constexpr double kEndInRangeX = 80.0 - 20.0 - 1.0;  // the far end less the LiDAR's range, less a metre
  const auto seed = static_cast<std::uint64_t>(FirstSeed() + 1);
  const Outcome on = RunMethod({"mcl_reloc", {}}, *sim, gt, hybrid, seed);
  const Outcome off = RunMethod({"mcl_reloc", {"reloc.pin_shift=0"}}, *sim, gt, hybrid, seed);
  // The accepted attempts' truth and whether they were right.
  const auto accepted = [&](const Outcome& o, const char* label) {
    std::vector<std::pair<Pose2, bool>> out;
    for (const RelocAttempt& a : o.attempts) {
      if (!a.accepted) continue;
      const Pose2 truth = gt.At(a.stamp)->ToPose2();
      out.push_back({truth, Within(a.pose, truth)});
      std::printf("%s %6.1f s truth x %.2f, accepted %.2f m off: %s\n", label, StampToSeconds(a.stamp - gt[0].stamp),
                  truth.x(), (a.pose.translation() - truth.translation()).norm(), a.reason.c_str());
    }
    return out;
  };
  const auto with_rule = accepted(on, "rule on ");
  const auto without = accepted(off, "rule off");
  ASSERT_FALSE(with_rule.empty());
  for (const auto& [truth, right] : with_rule) {
    EXPECT_TRUE(right) << "an accepted pose off the truth at x = " << truth.x();
    EXPECT_GE(truth.x(), kEndInRangeX) << "accepted before the LiDAR could see the corridor's end";
  }
  EXPECT_EQ(on.eval.false_relocalizations, 0);
  ASSERT_EQ(on.eval.kidnaps.size(), 1u);
  EXPECT_TRUE(on.eval.kidnaps[0].recovered) << "recovered once the end is in range, well before 48 s";
  // Without the rule the camera's word moved the robot before the LiDAR could pin it.
  EXPECT_TRUE(std::any_of(without.begin(), without.end(), [&](const auto& a) { return a.first.x() < kEndInRangeX; }));
}

}  // namespace
}  // namespace locstudio
