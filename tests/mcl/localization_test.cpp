// End-to-end runs of the MCL family through the pipeline adapters on the
// synthetic room: tracking, global localization, kidnapping, KLD, and
// determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "engine/core/config_io.h"
#include "engine/pipeline/mcl_localizers.h"
#include "engine/pipeline/runner.h"
#include "tests/mcl/synthetic_world.h"

namespace locstudio {
namespace {

using testing::DefaultRoute;
using testing::DriveRoute;
using testing::MakeRoomGrid;
using testing::SimOptions;
using testing::SimRun;
using testing::Simulate;

constexpr double kDeg = M_PI / 180.0;

struct Outcome {
  RunResult result;
  std::vector<double> pos_err, yaw_err;  // per scan
  double final_pos() const { return pos_err.back(); }
  double final_yaw() const { return yaw_err.back(); }
};

Outcome RunPipeline(const LocalizerEntry& entry, const std::vector<std::string>& overrides, const SimRun& sim,
                    const InitialPose& initial, std::uint64_t seed = 1) {
  Outcome o;
  auto factory = entry.make_factory();
  std::vector<ConfigView> views = factory->Parameters();
  for (const auto& ov : overrides) {
    const Status s = ApplyOverride(ov, views);
    EXPECT_TRUE(s.ok()) << s.ToString();
  }
  auto localizer = factory->Create(MakeRoomGrid(), seed);
  EXPECT_TRUE(localizer.ok()) << localizer.status().ToString();
  if (!localizer.ok()) return o;
  auto result = RunLocalizer(sim.log, **localizer, initial);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  if (!result.ok()) return o;
  o.result = std::move(result).value();
  const bool trace = std::getenv("LS_MCL_TRACE") != nullptr;  // per-scan table for tuning
  EXPECT_EQ(o.result.trajectory.size(), sim.truth.size());
  for (std::size_t i = 0; i < o.result.trajectory.size() && i < sim.truth.size(); ++i) {
    const Pose2 est = o.result.trajectory[i].pose.ToPose2();
    o.pos_err.push_back((est.translation() - sim.truth[i].translation()).norm());
    o.yaw_err.push_back(std::abs(AngleDiff(est.yaw(), sim.truth[i].yaw())));
    if (trace) {
      const StepDiagnostics& d = o.result.diagnostics[i];
      std::printf("%s %zu err %.3f %.2f upd %d n %d ess %.0f spread %.3f %.2f alpha %.3f reset %d\n",
                  entry.name.c_str(), i, o.pos_err.back(), o.yaw_err.back() / kDeg, d.updated ? 1 : 0, d.particles,
                  d.ess, d.spread_m, d.spread_rad / kDeg, d.emcl_alpha, d.reset ? 1 : 0);
    }
  }
  return o;
}

// Filter updates from scan `from` until the error first drops below 0.1 m
// and 3 deg and from then on stays below 0.2 m and 5 deg; -1 if never.
int UpdatesToReconverge(const Outcome& o, std::size_t from) {
  std::size_t calm = from;  // first scan after the last one outside the loose bound
  for (std::size_t i = from; i < o.pos_err.size(); ++i) {
    if (o.pos_err[i] >= 0.2 || o.yaw_err[i] >= 5 * kDeg) calm = i + 1;
  }
  for (std::size_t i = calm; i < o.pos_err.size(); ++i) {
    if (o.pos_err[i] < 0.1 && o.yaw_err[i] < 3 * kDeg) {
      int updates = 0;
      for (std::size_t j = from; j <= i; ++j) updates += o.result.diagnostics[j].updated ? 1 : 0;
      return updates;
    }
  }
  return -1;
}

SimRun DefaultSim(std::uint64_t seed = 3) {
  SimOptions o;
  o.seed = seed;
  return Simulate(*MakeRoomGrid(), DefaultRoute(), o);
}

void ExpectTracks(const Outcome& o) {
  ASSERT_FALSE(o.pos_err.empty());
  EXPECT_LT(o.final_pos(), 0.1);
  EXPECT_LT(o.final_yaw(), 3 * kDeg);
  double worst = 0.0;
  for (std::size_t i = o.pos_err.size() / 2; i < o.pos_err.size(); ++i) worst = std::max(worst, o.pos_err[i]);
  EXPECT_LT(worst, 0.25);
}

TEST(LocalizationTest, MclTracksFromTheKnownStart) {
  const SimRun sim = DefaultSim();
  const Outcome o = RunPipeline(MclEntry(), {}, sim, InitialPose::At(sim.truth.front()));
  ExpectTracks(o);
  EXPECT_EQ(o.result.diagnostics.back().particles, 1000);
}

TEST(LocalizationTest, AmclTracksFromTheKnownStartAndKldShrinksTheParticleCount) {
  const SimRun sim = DefaultSim();
  const Outcome o = RunPipeline(AmclEntry(), {}, sim, InitialPose::At(sim.truth.front()));
  ExpectTracks(o);
  EXPECT_LT(o.result.diagnostics.back().particles, 0.3 * 2000);
  // nav2's motion threshold: updates on the first scan and then every ~0.25 m.
  EXPECT_TRUE(o.result.diagnostics.front().updated);
  int updates = 0;
  for (const auto& d : o.result.diagnostics) updates += d.updated ? 1 : 0;
  EXPECT_LT(updates, static_cast<int>(o.result.diagnostics.size()) / 3);
  EXPECT_GT(updates, 40);
}

TEST(LocalizationTest, Emcl2TracksFromTheKnownStart) {
  const SimRun sim = DefaultSim();
  const Outcome o = RunPipeline(Emcl2Entry(), {}, sim, InitialPose::At(sim.truth.front()));
  ExpectTracks(o);
  for (const auto& d : o.result.diagnostics) EXPECT_TRUE(std::isfinite(d.emcl_alpha));
}

TEST(LocalizationTest, AmclGlobalLocalizationConverges) {
  const SimRun sim = DefaultSim(5);
  // nav2's laser model: its flat 1 + sum pz^3 keeps the cloud spread over
  // the first updates, which is what the KLD checks below need. (The
  // product model, our default, collapses it onto the pose at the first
  // scan of this simulated office.)
  const Outcome o = RunPipeline(AmclEntry(),
                                {"amcl.max_particles=20000", "amcl.recovery_alpha_slow=0.001",
                                 "amcl.recovery_alpha_fast=0.1", "amcl.laser_model_type=likelihood_field"},
                                sim, InitialPose::Global());
  ASSERT_FALSE(o.pos_err.empty());
  EXPECT_GT(o.pos_err.front(), 1.0);                         // it did start lost
  EXPECT_EQ(o.result.diagnostics.front().particles, 20000);  // KLD keeps them all while spread out
  EXPECT_LT(o.result.diagnostics.back().particles, 0.3 * 20000);
  EXPECT_LT(o.final_pos(), 0.1);
  EXPECT_LT(o.final_yaw(), 3 * kDeg);
}

// Drives part of the default route, then is teleported (odometry unaware)
// to `jump` relative to where it stood, and drives on from there.
SimRun KidnapSim(const Pose2& jump, std::size_t* kidnap_index) {
  std::vector<Pose2> truth = DriveRoute({{2.5, 1.5}, {2.5, 4.5}, {6.0, 4.5}}, 0.0);
  *kidnap_index = truth.size();
  const Pose2 landing = truth.back() * jump;
  const std::vector<Pose2> after = DriveRoute({landing.translation(),
                                               landing.translation() + Eigen::Vector2d(0.0, -1.0),
                                               {7.0, 1.5},
                                               {10.5, 3.5},
                                               {10.5, 4.5},
                                               {7.0, 4.5},
                                               {7.0, 2.0}},
                                              landing.yaw());
  truth.insert(truth.end(), after.begin(), after.end());
  SimOptions o;
  o.seed = 9;
  return Simulate(*MakeRoomGrid(), truth, o, {*kidnap_index});
}

TEST(LocalizationTest, AmclWithRecoveryReconvergesAfterAKidnap) {
  std::size_t k = 0;
  const SimRun sim = KidnapSim(Pose2(1.0, -1.5, 90 * kDeg), &k);  // 1.8 m and 90 deg
  // Motion noise near the simulated odometry's (a few percent): with nav2's
  // alpha = 0.2 the prediction spreads the cloud so much that the likelihood
  // average swings by itself and the injection feeds on its own dilution.
  const Outcome o = RunPipeline(AmclEntry(),
                                {"amcl.recovery_alpha_slow=0.001", "amcl.recovery_alpha_fast=0.1", "amcl.alpha1=0.02",
                                 "amcl.alpha2=0.02", "amcl.alpha3=0.02", "amcl.alpha4=0.02"},
                                sim, InitialPose::At(sim.truth.front()));
  ASSERT_GT(o.pos_err.size(), k);
  EXPECT_LT(o.final_pos(), 0.1);
  EXPECT_LT(o.final_yaw(), 3 * kDeg);
  EXPECT_LT(o.pos_err[k - 1], 0.1);  // tracking before the kidnap
  EXPECT_GT(o.pos_err[k], 1.0);      // lost right after it
  const int updates = UpdatesToReconverge(o, k);
  EXPECT_GE(updates, 0) << "never reconverged";
  EXPECT_LE(updates, 60);
  bool injected = false;
  for (std::size_t i = k; i < o.result.diagnostics.size(); ++i) injected |= o.result.diagnostics[i].reset;
  EXPECT_TRUE(injected);
}

TEST(LocalizationTest, Emcl2ReconvergesAfterASmallKidnap) {
  std::size_t k = 0;
  const SimRun sim = KidnapSim(Pose2(0.4, 0.3, 15 * kDeg), &k);  // 0.5 m and 15 deg
  // With emcl2's defaults (alpha_threshold 0.5, odometry noise for a real
  // base) the penetration check of this 10 m, 270 deg scanner flags a cloud
  // a few degrees wide, so expansion resets fire on every scan and keep the
  // cloud that wide; a lower threshold and odometry noise near the simulated
  // one let the cloud settle, so that a reset means a real surprise.
  const Outcome o = RunPipeline(Emcl2Entry(),
                                {"emcl2.alpha_threshold=0.3", "emcl2.odom_fw_dev_per_fw=0.05",
                                 "emcl2.odom_rot_dev_per_fw=0.02", "emcl2.odom_rot_dev_per_rot=0.05"},
                                sim, InitialPose::At(sim.truth.front()));
  ASSERT_GT(o.pos_err.size(), k);
  EXPECT_LT(o.pos_err[k - 1], 0.1);
  EXPECT_GT(o.pos_err[k], 0.2);  // partly corrected at once by the sensor reset
  EXPECT_LT(o.result.diagnostics[k].emcl_alpha, 0.3);
  int resets_before = 0;
  for (std::size_t i = k / 2; i < k; ++i) resets_before += o.result.diagnostics[i].reset ? 1 : 0;
  EXPECT_LT(resets_before, static_cast<int>(k / 10));  // settled: resets are rare before the kidnap
  const int updates = UpdatesToReconverge(o, k);
  EXPECT_GE(updates, 0) << "never reconverged";
  EXPECT_LE(updates, 30);
  EXPECT_TRUE(o.result.diagnostics[k].reset);
  EXPECT_LT(o.final_pos(), 0.1);
  EXPECT_LT(o.final_yaw(), 3 * kDeg);
}

TEST(LocalizationTest, SameSeedSameTrajectoryBitForBitOtherSeedDiffers) {
  SimOptions so;
  const SimRun sim = Simulate(*MakeRoomGrid(), DriveRoute({{2.5, 1.5}, {2.5, 4.5}, {5.0, 4.5}}, 0.0), so);
  for (const LocalizerEntry& entry : {MclEntry(), AmclEntry(), Emcl2Entry()}) {
    const Outcome a = RunPipeline(entry, {}, sim, InitialPose::At(sim.truth.front()), 17);
    const Outcome b = RunPipeline(entry, {}, sim, InitialPose::At(sim.truth.front()), 17);
    const Outcome c = RunPipeline(entry, {}, sim, InitialPose::At(sim.truth.front()), 18);
    ASSERT_EQ(a.result.trajectory.size(), b.result.trajectory.size());
    ASSERT_EQ(a.result.trajectory.size(), c.result.trajectory.size());
    bool differs = false;
    for (std::size_t i = 0; i < a.result.trajectory.size(); ++i) {
      const StampedPose &pa = a.result.trajectory[i], &pb = b.result.trajectory[i], &pc = c.result.trajectory[i];
      ASSERT_EQ(pa.pose.translation(), pb.pose.translation()) << entry.name << " scan " << i;
      ASSERT_EQ(pa.pose.rotation().coeffs(), pb.pose.rotation().coeffs()) << entry.name << " scan " << i;
      differs |= pa.pose.translation() != pc.pose.translation();
    }
    EXPECT_TRUE(differs) << entry.name;
  }
}

// The default run with the wheel odometry stalled (reporting no motion)
// from scan `from` for `count` scans while the robot drives on.
SimRun StalledOdometrySim(std::size_t from, std::size_t count) {
  const SimRun sim = DefaultSim();
  const Timestamp t0 = sim.stamps[from], t1 = sim.stamps[from + count];
  std::optional<Pose2> at_t0, at_t1;
  for (const auto& e : sim.log) {
    if (const auto* o = std::get_if<Odometry>(&e)) {
      if (!at_t0 && o->stamp >= t0) at_t0 = o->T_odom_base;
      if (!at_t1 && o->stamp >= t1) at_t1 = o->T_odom_base;
    }
  }
  SimRun out = sim;
  out.log = SensorLog();
  for (const auto& e : sim.log) {
    if (const auto* o = std::get_if<Odometry>(&e); o != nullptr && o->stamp >= t0) {
      Odometry stalled = *o;
      stalled.T_odom_base = o->stamp < t1 ? *at_t0 : *at_t0 * (at_t1->Inverse() * o->T_odom_base);
      out.log.Add(stalled);
    } else {
      out.log.Add(e);
    }
  }
  return out;
}

TEST(LocalizationTest, WithLidarOdometryAsTheMotionSourceTheFiltersTrackThroughAStalledOdometry) {
  // 2 s of stalled odometry while the robot drives about 1 m: following the
  // wheel odometry, each filter is left behind; moved by LiDAR odometry,
  // each tracks as on the clean run.
  constexpr std::size_t kFrom = 60, kCount = 20;
  const SimRun sim = StalledOdometrySim(kFrom, kCount);
  const double driven = (sim.truth[kFrom + kCount].translation() - sim.truth[kFrom].translation()).norm();
  ASSERT_GT(driven, 0.5);
  for (const LocalizerEntry& entry : {MclEntry(), AmclEntry(), Emcl2Entry()}) {
    SCOPED_TRACE(entry.name);
    const Outcome wheel = RunPipeline(entry, {}, sim, InitialPose::At(sim.truth.front()));
    ASSERT_FALSE(wheel.pos_err.empty());
    double wheel_worst = 0.0;
    for (std::size_t i = kFrom; i <= kFrom + kCount; ++i) wheel_worst = std::max(wheel_worst, wheel.pos_err[i]);
    std::printf("%s: worst error in the stall, wheel odometry %.3f m\n", entry.name.c_str(), wheel_worst);
    EXPECT_GT(wheel_worst, 0.25);
    const Outcome lidar =
        RunPipeline(entry, {entry.name + ".motion_source=lidar_odom"}, sim, InitialPose::At(sim.truth.front()));
    ExpectTracks(lidar);
    double worst = 0.0;
    for (std::size_t i = kFrom; i <= kFrom + kCount; ++i) worst = std::max(worst, lidar.pos_err[i]);
    std::printf("%s: worst error in the stall, LiDAR odometry %.3f m\n", entry.name.c_str(), worst);
    EXPECT_LT(worst, 0.15);
    // The matcher's score is in the health signals.
    EXPECT_TRUE(std::isfinite(lidar.result.diagnostics[kFrom].scan_match_score));
    EXPECT_FALSE(std::isfinite(wheel.result.diagnostics[kFrom].scan_match_score));
  }
}

TEST(LocalizationTest, FactoriesExposeTheirSectionsAndValidate) {
  for (const LocalizerEntry& entry : {MclEntry(), AmclEntry(), Emcl2Entry()}) {
    auto factory = entry.make_factory();
    std::vector<ConfigView> views = factory->Parameters();
    ASSERT_EQ(views.size(), 1u);
    EXPECT_EQ(views[0].section(), entry.name);
    ASSERT_NE(views[0].Find("motion_source"), nullptr) << entry.name;
    EXPECT_FALSE(ApplyOverride(entry.name + ".motion_source=gps", views).ok());
    EXPECT_FALSE(factory->Create(nullptr, 1).ok()) << entry.name;
  }
  auto amcl = AmclEntry().make_factory();
  std::vector<ConfigView> views = amcl->Parameters();
  ASSERT_TRUE(ApplyOverride("amcl.min_particles=5000", views).ok());
  const auto bad = amcl->Create(MakeRoomGrid(), 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("amcl.min_particles"), std::string::npos) << bad.status().message();
  // The YAML written from the table reads back (defaults.yaml round trip),
  // the embedded LiDAR odometry's settings as a nested mapping.
  auto mcl = MclEntry().make_factory();
  std::vector<ConfigView> mv = mcl->Parameters();
  const std::string yaml = ConfigToYaml(mv, true);
  EXPECT_NE(yaml.find("\n  lidar_odom:\n    # readings beyond are not matched"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\n    search:\n      # correlative search +- in x and y ([0, 5] m)\n      linear_window: 0.2\n"),
            std::string::npos)
      << yaml;
  EXPECT_TRUE(LoadConfigYamlText(yaml, "defaults.yaml", mv).ok());
}

TEST(LocalizationTest, EachFilterTunesItsEmbeddedLidarOdometryUnderItsOwnSection) {
  for (const LocalizerEntry& entry : {MclEntry(), AmclEntry(), Emcl2Entry()}) {
    SCOPED_TRACE(entry.name);
    auto factory = entry.make_factory();
    std::vector<ConfigView> views = factory->Parameters();
    for (const char* key : {"lidar_odom.max_range", "lidar_odom.submap.resolution", "lidar_odom.match.sigma",
                            "lidar_odom.search.linear_window", "lidar_odom.refine.prior_rotation_sigma"}) {
      EXPECT_NE(views[0].Find(key), nullptr) << key;
    }
    // One LidarOdometryConfig: the same defaults as the lidar_odom pipeline.
    const BoundField* embedded = views[0].Find("lidar_odom.refine.prior_rotation_sigma");
    ASSERT_NE(embedded, nullptr);
    EXPECT_EQ(views[0].GetText(*embedded), "0.2");
    ASSERT_TRUE(ApplyOverride(entry.name + ".lidar_odom.search.linear_window=0.3", views).ok());
    ASSERT_TRUE(ApplyOverride(entry.name + ".lidar_odom.match.max_distance=0.05", views).ok());
    const auto bad = factory->Create(MakeRoomGrid(), 1);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.status().message().find(entry.name + ".lidar_odom.match.max_distance"), std::string::npos)
        << bad.status().message();
  }
  // The settings reach the odometry: with min_points out of reach it never
  // matches (no match score), with the defaults it matches every scan after
  // the first.
  SimOptions so;
  const SimRun sim = Simulate(*MakeRoomGrid(), DriveRoute({{2.5, 1.5}, {2.5, 3.5}}, M_PI / 2), so);
  const InitialPose start = InitialPose::At(sim.truth[0]);
  const Outcome matched = RunPipeline(AmclEntry(), {"amcl.motion_source=lidar_odom"}, sim, start);
  const Outcome unmatched =
      RunPipeline(AmclEntry(), {"amcl.motion_source=lidar_odom", "amcl.lidar_odom.min_points=100000"}, sim, start);
  ASSERT_GT(matched.result.diagnostics.size(), 10u);
  ASSERT_EQ(unmatched.result.diagnostics.size(), matched.result.diagnostics.size());
  for (std::size_t i = 1; i < matched.result.diagnostics.size(); ++i) {
    EXPECT_TRUE(std::isfinite(matched.result.diagnostics[i].scan_match_score)) << i;
    EXPECT_FALSE(std::isfinite(unmatched.result.diagnostics[i].scan_match_score)) << i;
  }
}

}  // namespace
}  // namespace locstudio
