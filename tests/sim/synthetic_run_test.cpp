#include "engine/sim/synthetic_run.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

TEST(SyntheticRunTest, SameSeedSameRunOtherSeedOtherEstimate) {
  SyntheticRunConfig c;
  const SyntheticRun a = MakeSyntheticRun(c), b = MakeSyntheticRun(c);
  ASSERT_EQ(a.estimate.size(), b.estimate.size());
  for (std::size_t i = 0; i < a.estimate.size(); ++i) {
    ASSERT_EQ(a.estimate[i].pose.translation(), b.estimate[i].pose.translation());
  }
  c.seed = 2;
  const SyntheticRun d = MakeSyntheticRun(c);
  EXPECT_NE(a.estimate[500].pose.translation(), d.estimate[500].pose.translation());
  EXPECT_EQ(a.ground_truth[500].pose.translation(), d.ground_truth[500].pose.translation());
}

TEST(SyntheticRunTest, TruthDrivesTheLoopAtTheConfiguredSpeed) {
  SyntheticRunConfig c;
  const SyntheticRun r = MakeSyntheticRun(c);
  EXPECT_EQ(r.ground_truth.size(), 1201u);  // 120 s at 10 Hz, both ends
  // Path length = speed x duration, up to the chord-vs-arc shortfall in corners.
  EXPECT_NEAR(r.ground_truth.PathLength(), c.speed_mps * c.duration_s, 0.01);
  // The loop stays inside its rectangle.
  for (const auto& p : r.ground_truth) {
    EXPECT_GE(p.pose.translation().x(), -1e-9);
    EXPECT_LE(p.pose.translation().x(), c.loop_width_m + 1e-9);
    EXPECT_GE(p.pose.translation().y(), -1e-9);
    EXPECT_LE(p.pose.translation().y(), c.loop_height_m + 1e-9);
  }
}

TEST(SyntheticRunTest, CorrectionsBoundTheDrift) {
  SyntheticRunConfig c;
  c.correction_interval_s = 0.0;
  const SyntheticRun free_run = MakeSyntheticRun(c);
  c.correction_interval_s = 5.0;
  const SyntheticRun corrected = MakeSyntheticRun(c);
  auto final_error = [](const SyntheticRun& r) {
    return (r.estimate.poses().back().pose.translation() - r.ground_truth.poses().back().pose.translation()).norm();
  };
  EXPECT_GT(final_error(free_run), final_error(corrected));
}

TEST(SyntheticRunTest, GroundTruthPointsLieOnTheTruth) {
  SyntheticRunConfig c;
  const SyntheticRun r = MakeSyntheticRun(c);
  ASSERT_EQ(r.gt_points.size(), 8u);
  for (const auto& p : r.gt_points) {
    const auto pose = r.ground_truth.At(p.stamp);
    ASSERT_TRUE(pose);
    EXPECT_NEAR(pose->translation().x(), p.x_m, 1e-12);
    EXPECT_NEAR(pose->translation().y(), p.y_m, 1e-12);
  }
  EXPECT_TRUE(c.Validate().ok());
  c.duration_s = 36000;
  c.rate_hz = 1000;
  EXPECT_FALSE(c.Validate().ok());
}

}  // namespace
}  // namespace locstudio
