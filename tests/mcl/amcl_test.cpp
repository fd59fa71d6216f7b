// AMCL's adaptive parts on the synthetic room, watched after every update:
// the KLD-sampling particle count, random-particle injection (Probabilistic
// Robotics Table 8.3) and the resampling interval.

#include "engine/mcl/amcl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/mcl/free_space_sampler.h"
#include "engine/mcl/kld_histogram.h"
#include "tests/mcl/filter_replay.h"
#include "tests/mcl/synthetic_world.h"

namespace locstudio {
namespace {

using testing::DefaultRoute;
using testing::MakeRoomGrid;
using testing::ReplayFilter;
using testing::SimOptions;
using testing::Simulate;
using testing::SimulateScan;

std::unique_ptr<Amcl> MakeAmcl(const AmclConfig& c, std::uint64_t seed = 1) {
  auto amcl = Amcl::Create(MakeRoomGrid(), c, seed);
  EXPECT_TRUE(amcl.ok()) << amcl.status().ToString();
  return amcl.ok() ? std::move(amcl).value() : nullptr;
}

TEST(AmclTest, ParticleCountStaysInItsBoundsAndStopsWhereTheKldBoundDoesAtEveryResampling) {
  // Global localization: the count starts at max_particles and falls as
  // the cloud converges. After each resampling, the particles are in the
  // order they were drawn: KLD-sampling (Fox 2003, Table 1) stops at the
  // first n whose k occupied bins give KldSampleLimit(k) <= n, so every
  // shorter prefix must be below its own bound.
  AmclConfig c;
  c.min_particles = 300;
  c.max_particles = 8000;
  c.recovery_alpha_slow = 0.001;
  c.recovery_alpha_fast = 0.1;
  auto amcl = MakeAmcl(c, 2);
  ASSERT_NE(amcl, nullptr);
  ASSERT_TRUE(amcl->GlobalLocalization().ok());
  ASSERT_EQ(amcl->particles().size(), 8000u);
  SimOptions o;
  o.seed = 5;
  const testing::SimRun run = Simulate(*MakeRoomGrid(), DefaultRoute(), o);
  std::size_t previous = amcl->particles().size(), smallest = previous, resamplings = 0, below_max = 0;
  ReplayFilter(*amcl, run, [&](std::size_t i, const FilterUpdate& u) {
    const std::vector<PoseSample>& p = amcl->particles();
    ASSERT_EQ(static_cast<std::size_t>(u.particles), p.size()) << i;
    if (u.updated) {
      // The ESS is of the set weighed, before KLD shrinks it: never above
      // the weighed count, though it may be above the count kept.
      ASSERT_EQ(static_cast<std::size_t>(u.weighed), previous) << i;
      ASSERT_LE(u.ess, u.weighed + 1e-6) << i;
    }
    ASSERT_GE(p.size(), 300u) << i;
    ASSERT_LE(p.size(), 8000u) << i;
    if (!u.resampled) {
      ASSERT_EQ(p.size(), previous) << i;  // only resampling changes the count
      return;
    }
    ++resamplings;
    KldHistogram h;
    h.Reset(p.size());
    for (std::size_t n = 1; n <= p.size(); ++n) {
      h.Insert(p[n - 1].pose);
      const int limit = KldSampleLimit(h.bins(), c.pf_err, c.pf_z, c.min_particles, c.max_particles);
      if (n < p.size()) {
        ASSERT_LT(static_cast<int>(n), limit) << "scan " << i << ": KLD would have stopped at " << n;
      } else if (n < 8000u) {
        ASSERT_GE(static_cast<int>(n), limit) << "scan " << i << ": stopped below the bound";
      }
    }
    below_max += p.size() < 8000u ? 1 : 0;
    smallest = std::min(smallest, p.size());
    previous = p.size();
  });
  std::printf("%zu resamplings, %zu below max_particles, smallest count %zu\n", resamplings, below_max, smallest);
  EXPECT_GT(resamplings, 20u);
  EXPECT_GT(below_max, 10u);   // the bound did bite
  EXPECT_LT(smallest, 1000u);  // converged: a few bins' worth
}

TEST(AmclTest, TheEssIsOfTheWeighedSetWhichKldThenShrinks) {
  // Tracking from a known pose with nav2's counts: the first update weighs
  // max_particles close to the truth (similar weights, a high ESS) and KLD
  // keeps a few hundred. The ESS can exceed the kept count, never the
  // weighed one; the health plots show both counts for that reason.
  AmclConfig c;
  c.update_min_d = c.update_min_a = 0.0;
  auto amcl = MakeAmcl(c, 4);
  ASSERT_NE(amcl, nullptr);
  const Pose2 home(2.5, 1.5, 0.0);
  amcl->SetPose(home, Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal());
  SimOptions o;
  const FilterUpdate u = amcl->Update(Pose2(), SimulateScan(*MakeRoomGrid(), home, o, 7));
  ASSERT_TRUE(u.updated);
  EXPECT_EQ(u.weighed, c.max_particles);
  EXPECT_LT(u.particles, u.weighed);
  EXPECT_LE(u.ess, u.weighed + 1e-6);
  EXPECT_GT(u.ess, u.particles) << "weighed " << u.weighed << ", kept " << u.particles;
}

// The robot stands at `home` for 30 scans (each with its own range
// noise), then is carried off (the odometry unaware) and sees 20 scans taken
// at `away`; every scan updates, with no motion.
struct InjectionRun {
  static constexpr std::size_t kKidnap = 30, kScans = 40;
  std::vector<FilterUpdate> updates;
  std::vector<double> near_home;  // share of particles within 1 m of home
  std::vector<double> near_away;  // ... of away
  std::vector<double> w_diff;     // max(0, 1 - w_fast / w_slow) after each update
};

InjectionRun RunKidnap(const AmclConfig& c, ParticleFilter::InjectionProposal proposal = nullptr) {
  InjectionRun out;
  auto amcl = MakeAmcl(c, 3);
  if (amcl == nullptr) return out;
  amcl->SetInjectionProposal(std::move(proposal));
  const auto grid = MakeRoomGrid();
  SimOptions o;
  const Pose2 home(2.5, 1.5, 0.0), away(9.0, 5.5, 2.0);
  amcl->SetPose(home, Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal());
  for (std::size_t i = 0; i < InjectionRun::kScans; ++i) {
    const Pose2 at = i < InjectionRun::kKidnap ? home : away;
    out.updates.push_back(amcl->Update(Pose2(), SimulateScan(*grid, at, o, 100 + i)));
    std::size_t near_home = 0, near_away = 0;
    for (const auto& p : amcl->particles()) {
      near_home += (p.pose.translation() - home.translation()).norm() < 1.0 ? 1 : 0;
      near_away += (p.pose.translation() - away.translation()).norm() < 1.0 ? 1 : 0;
    }
    const auto n = static_cast<double>(amcl->particles().size());
    out.near_home.push_back(static_cast<double>(near_home) / n);
    out.near_away.push_back(static_cast<double>(near_away) / n);
    out.w_diff.push_back(amcl->w_slow() > 0.0 ? std::max(0.0, 1.0 - amcl->w_fast() / amcl->w_slow()) : 0.0);
  }
  return out;
}

TEST(AmclTest, RecoveryInjectsRandomParticlesWhenTheShortTermLikelihoodDrops) {
  AmclConfig c;
  c.update_min_d = c.update_min_a = 0.0;
  c.min_particles = c.max_particles = 2000;  // a fixed count: KLD's stopping rule would bias the shares
  c.recovery_alpha_slow = 0.001;
  c.recovery_alpha_fast = 0.1;
  const InjectionRun with = RunKidnap(c);
  ASSERT_EQ(with.updates.size(), InjectionRun::kScans);
  const std::size_t k = InjectionRun::kKidnap;
  // At home the likelihood holds steady: w_fast stays with w_slow, and
  // (almost) no particle is replaced.
  for (std::size_t i = 0; i < k; ++i) {
    EXPECT_LT(with.w_diff[i], 0.01) << i;
    EXPECT_GT(with.near_home[i], 0.98) << i;
  }
  // Carried off, the short-term average falls below the long-term one at
  // the first foreign scan and keeps falling: every resampling replaces a
  // share w_diff of the particles by uniform free-space poses (Table 8.3,
  // line 13). At the first one, these are the only particles away from
  // home; of them, all but those that land within 1 m of home.
  for (std::size_t i = k; i < k + 5; ++i) {
    ASSERT_TRUE(with.updates[i].resampled) << i;
    EXPECT_TRUE(with.updates[i].reset) << i;
    EXPECT_GT(with.w_diff[i], i == k ? 0.03 : with.w_diff[i - 1]) << i;
  }
  const double free_m2 = static_cast<double>(FreeSpaceSampler(*MakeRoomGrid()).cell_count()) * 0.05 * 0.05;
  const double w = with.w_diff[k];
  const double expected = w * (1.0 - M_PI / free_m2);
  std::printf("first scan after the kidnap: w_diff %.3f, share away from home %.3f (expected %.3f)\n", w,
              1.0 - with.near_home[k], expected);
  EXPECT_NEAR(1.0 - with.near_home[k], expected, 4.0 * std::sqrt(w * (1.0 - w) / 2000.0));
  // Without the recovery alphas nothing is injected: the cloud stays at
  // home, and no update reports a reset. With them, random particles reach
  // the new pose.
  c.recovery_alpha_slow = c.recovery_alpha_fast = 0.0;
  const InjectionRun without = RunKidnap(c);
  ASSERT_EQ(without.updates.size(), InjectionRun::kScans);
  for (const FilterUpdate& u : without.updates) EXPECT_FALSE(u.reset);
  for (std::size_t i = 0; i < InjectionRun::kScans; ++i) EXPECT_EQ(without.near_home[i], 1.0) << i;
  EXPECT_GT(with.near_away.back(), 0.01);
  EXPECT_EQ(without.near_away.back(), 0.0);
}

// fusion AMCL's camera proposal (ParticleFilter::SetInjectionProposal):
// injected particles are drawn from it where it gives a pose, uniformly
// where it gives none. A proposal that always says "at `away`" puts every
// injected particle there, so the share near `away` at the first foreign
// scan is w_diff itself, and the cloud is there within a few scans; one
// that never answers is AMCL's uniform injection.
TEST(AmclTest, InjectionDrawsFromTheProposalWhereItAnswers) {
  AmclConfig c;
  c.update_min_d = c.update_min_a = 0.0;
  c.min_particles = c.max_particles = 2000;
  c.recovery_alpha_slow = 0.001;
  c.recovery_alpha_fast = 0.1;
  const Pose2 away(9.0, 5.5, 2.0);
  int asked = 0;
  const InjectionRun proposed = RunKidnap(c, [&](Rng&) -> std::optional<Pose2> {
    ++asked;
    return away;
  });
  ASSERT_EQ(proposed.updates.size(), InjectionRun::kScans);
  const std::size_t k = InjectionRun::kKidnap;
  EXPECT_GT(asked, 0);
  const double w = proposed.w_diff[k];
  EXPECT_NEAR(proposed.near_away[k], w, 4.0 * std::sqrt(w * (1.0 - w) / 2000.0) + 1e-3);
  EXPECT_GT(proposed.near_away.back(), 0.9);
  const InjectionRun silent = RunKidnap(c, [](Rng&) -> std::optional<Pose2> { return std::nullopt; });
  const InjectionRun uniform = RunKidnap(c);
  for (std::size_t i = 0; i < InjectionRun::kScans; ++i) {
    EXPECT_EQ(silent.near_away[i], uniform.near_away[i]) << i;  // the same draws: nullopt costs no random number
  }
  EXPECT_LT(uniform.near_away[k], 0.5 * proposed.near_away[k]);
}

TEST(AmclTest, ResamplesOnlyEveryResampleIntervalUpdates) {
  SimOptions o;
  o.seed = 6;
  const testing::SimRun run = Simulate(*MakeRoomGrid(), DefaultRoute(), o);
  for (const int interval : {1, 3}) {
    AmclConfig c;
    c.update_min_d = c.update_min_a = 0.0;  // every scan updates
    c.resample_interval = interval;
    auto amcl = MakeAmcl(c);
    ASSERT_NE(amcl, nullptr);
    amcl->SetPose(run.truth.front(), Eigen::Vector3d(0.1 * 0.1, 0.1 * 0.1, 0.05 * 0.05).asDiagonal());
    int updates = 0;
    ReplayFilter(*amcl, run, [&](std::size_t i, const FilterUpdate& u) {
      ASSERT_TRUE(u.updated) << i;
      ++updates;
      EXPECT_EQ(u.resampled, updates % interval == 0) << interval << " update " << updates;
      // A resampling leaves uniform weights; between resamplings the
      // weights carry the likelihoods of the updates since.
      double lo = 1.0, hi = 0.0;
      for (const auto& p : amcl->particles()) {
        lo = std::min(lo, p.weight);
        hi = std::max(hi, p.weight);
      }
      if (u.resampled) {
        EXPECT_EQ(lo, hi) << i;
      } else {
        EXPECT_GT(hi, lo * (1.0 + 1e-6)) << i;
      }
    });
    EXPECT_GT(updates, 100);
    // A reset restarts the count: the first update after it is the first of an interval.
    amcl->SetPose(run.truth.front(), Eigen::Matrix3d::Identity() * 1e-4);
    const FilterUpdate first = amcl->Update(Pose2(), SimulateScan(*MakeRoomGrid(), run.truth.front(), o, 1));
    EXPECT_EQ(first.resampled, interval == 1) << interval;
  }
}

}  // namespace
}  // namespace locstudio
