#include "engine/mcl/particle_set.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/mcl/kld_histogram.h"

namespace locstudio {
namespace {

std::vector<PoseSample> HandMadeWeights() {
  // Weights 0.05, 0.15, 0.3, 0.5 on four distinguishable poses.
  return {{Pose2(0, 0, 0), 0.05}, {Pose2(1, 0, 0), 0.15}, {Pose2(2, 0, 0), 0.3}, {Pose2(3, 0, 0), 0.5}};
}

TEST(ParticleSetTest, LowVarianceResamplingIsUnbiasedAndLowVariance) {
  const std::vector<PoseSample> in = HandMadeWeights();
  const std::size_t m = 10;  // expected counts 0.5, 1.5, 3, 5
  const double expected[] = {0.5, 1.5, 3.0, 5.0};
  double mean[4] = {0, 0, 0, 0};
  const int trials = 20000;
  Rng rng(42);
  std::vector<PoseSample> out;
  for (int t = 0; t < trials; ++t) {
    LowVarianceResample(in, m, rng, &out);
    ASSERT_EQ(out.size(), m);
    int count[4] = {0, 0, 0, 0};
    for (const auto& s : out) {
      ++count[static_cast<int>(std::lround(s.pose.x()))];
      EXPECT_DOUBLE_EQ(s.weight, 0.1);
    }
    for (int i = 0; i < 4; ++i) {
      // Systematic resampling: every count is the floor or the ceiling of m * w.
      ASSERT_GE(count[i], std::floor(expected[i])) << i;
      ASSERT_LE(count[i], std::ceil(expected[i])) << i;
      mean[i] += count[i];
    }
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(mean[i] / trials, expected[i], 0.01 * 5.0) << i;
  // The two fractional counts are each hit half of the time (binomial std ~0.0035).
  EXPECT_NEAR(mean[0] / trials, 0.5, 0.015);
  EXPECT_NEAR(mean[1] / trials, 1.5, 0.015);
}

TEST(ParticleSetTest, ResamplingWorksOnUnnormalizedWeights) {
  std::vector<PoseSample> in = HandMadeWeights();
  for (auto& s : in) s.weight *= 7.0;
  Rng rng(1);
  std::vector<PoseSample> out;
  LowVarianceResample(in, 1000, rng, &out);
  int heaviest = 0;
  for (const auto& s : out) heaviest += s.pose.x() == 3.0 ? 1 : 0;
  EXPECT_EQ(heaviest, 500);
}

TEST(ParticleSetTest, EffectiveSampleSizeOfUniformAndPeakedWeights) {
  std::vector<PoseSample> s(100, PoseSample{Pose2(), 0.01});
  EXPECT_NEAR(EffectiveSampleSize(s), 100.0, 1e-9);
  for (auto& p : s) p.weight = 0.0;
  s[3].weight = 1.0;
  EXPECT_NEAR(EffectiveSampleSize(s), 1.0, 1e-12);
  std::vector<PoseSample> h = HandMadeWeights();  // 1 / (0.0025 + 0.0225 + 0.09 + 0.25)
  EXPECT_NEAR(EffectiveSampleSize(h), 1.0 / 0.365, 1e-12);
}

TEST(ParticleSetTest, StatisticsUseACircularMeanForYaw) {
  // Two particles at +-170 deg: the mean heading is 180 deg, not 0.
  const double a = 170.0 * M_PI / 180.0;
  std::vector<PoseSample> s = {{Pose2(1, 2, a), 0.5}, {Pose2(3, 2, -a), 0.5}};
  const PoseStatistics st = ComputeStatistics(s);
  EXPECT_NEAR(std::abs(st.mean.yaw()), M_PI, 1e-12);
  EXPECT_NEAR(st.mean.x(), 2.0, 1e-12);
  EXPECT_NEAR(st.covariance(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(st.covariance(1, 1), 0.0, 1e-12);
  EXPECT_NEAR(st.spread_rad, 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(st.spread_m, 1.0, 1e-12);
}

TEST(ParticleSetTest, GaussianCloudHasTheRequestedMoments) {
  Eigen::Matrix3d cov;
  cov << 0.04, 0.01, 0.0, 0.01, 0.09, 0.0, 0.0, 0.0, 0.01;
  Rng rng(3);
  std::vector<PoseSample> s;
  SampleGaussianCloud(Pose2(1.0, -2.0, 3.0), cov, 20000, rng, &s);
  const PoseStatistics st = ComputeStatistics(s);
  EXPECT_NEAR(st.mean.x(), 1.0, 0.01);
  EXPECT_NEAR(st.mean.y(), -2.0, 0.01);
  EXPECT_NEAR(st.mean.yaw(), 3.0, 0.01);  // wraps across pi without harm
  EXPECT_NEAR(st.covariance(0, 0), 0.04, 0.04 * 0.05);
  EXPECT_NEAR(st.covariance(1, 1), 0.09, 0.09 * 0.05);
  EXPECT_NEAR(st.covariance(0, 1), 0.01, 0.003);
  EXPECT_NEAR(st.covariance(2, 2), 0.01, 0.01 * 0.05);
}

TEST(ParticleSetTest, MotionThresholdFollowsNav2) {
  EXPECT_FALSE(MotionExceeds(Pose2(0.2, 0.1, 0.1), 0.25, 0.2));
  EXPECT_TRUE(MotionExceeds(Pose2(0.2, 0.2, 0.0), 0.25, 0.2));  // 0.283 m
  EXPECT_TRUE(MotionExceeds(Pose2(0.0, 0.0, -0.21), 0.25, 0.2));
  EXPECT_TRUE(MotionExceeds(Pose2(), 0.0, 0.0));  // thresholds 0: every scan
}

TEST(KldTest, SampleLimitMatchesFoxsBound) {
  // k = 10, pf_err = 0.05, z = 0.99: b = 2/81, x = 1 - b + sqrt(b) * 0.99.
  const double b = 2.0 / 81.0;
  const double x = 1.0 - b + std::sqrt(b) * 0.99;
  const int n = static_cast<int>(std::ceil(9.0 / 0.1 * x * x * x));
  EXPECT_EQ(KldSampleLimit(10, 0.05, 0.99, 1, 100000), n);
  EXPECT_EQ(n, 131);
  EXPECT_EQ(KldSampleLimit(10, 0.05, 0.99, 500, 2000), 500);
  EXPECT_EQ(KldSampleLimit(1000, 0.05, 0.99, 500, 2000), 2000);
  EXPECT_EQ(KldSampleLimit(1, 0.05, 0.99, 500, 2000), 500);
}

TEST(KldTest, HistogramBinsAreHalfMetreAndTenDegrees) {
  KldHistogram h;
  h.Reset(16);
  EXPECT_EQ(h.Insert(Pose2(0.1, 0.1, 0.01)), 0);
  EXPECT_EQ(h.Insert(Pose2(0.4, 0.49, 0.17)), 0);  // same bin
  EXPECT_EQ(h.Insert(Pose2(0.6, 0.1, 0.01)), 1);   // next x bin
  EXPECT_EQ(h.Insert(Pose2(0.1, 0.1, 0.2)), 2);    // next yaw bin
  EXPECT_EQ(h.Insert(Pose2(-0.1, 0.1, 0.0)), 3);   // negative side
  EXPECT_EQ(h.bins(), 4);
  EXPECT_EQ(h.Insert(Pose2(5.0, 5.0, 0.0)), 4);  // far away: its own cluster
  EXPECT_EQ(h.Insert(Pose2(-3.0, 0.0, M_PI)), 5);
  EXPECT_EQ(h.Insert(Pose2(-3.0, 0.0, -M_PI + 0.01)), 5);  // pi and -pi share a bin
  EXPECT_EQ(h.Cluster(), 3);
  EXPECT_EQ(h.label(0), h.label(3));
  EXPECT_NE(h.label(0), h.label(4));
  // Growing past the sized capacity keeps every bin.
  for (int i = 0; i < 200; ++i) h.Insert(Pose2(i * 1.0, 20.0, 0.0));
  EXPECT_EQ(h.bins(), 206);
}

TEST(KldTest, HeaviestClusterIgnoresAFarLighterGroup) {
  std::vector<PoseSample> s;
  for (int i = 0; i < 60; ++i) s.push_back({Pose2(1.0 + 0.001 * i, 1.0, 0.0), 1.0});
  for (int i = 0; i < 40; ++i) s.push_back({Pose2(8.0, 5.0 + 0.001 * i, 1.0), 1.0});
  KldHistogram h;
  std::vector<int> bins;
  std::vector<PoseSample> scratch;
  const ClusterEstimate e = HeaviestCluster(s, h, &bins, &scratch);
  EXPECT_EQ(e.clusters, 2);
  EXPECT_NEAR(e.weight_fraction, 0.6, 1e-12);
  EXPECT_NEAR(e.stats.mean.x(), 1.0295, 1e-9);
  EXPECT_NEAR(e.stats.mean.yaw(), 0.0, 1e-12);
}

}  // namespace
}  // namespace locstudio
