// People counting (engine/vision/people_detector.h), Algorithm 2 of the VACF
// paper: non-maximum suppression on hand cases, the simulated detector's
// statistics, and PeopleCounter's schedule: the rate it runs at, the one
// period it lags, and the same counts with and without the worker thread.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/vision/people_detector.h"

namespace locstudio {
namespace {

constexpr Timestamp kFrame = 33'333'333;  // 30 Hz camera

TEST(NonMaxSuppressionTest, KeepsTheStrongerOfOverlappingBoxes) {
  // a and b overlap with IoU 80 / 120 = 0.667; c is apart.
  const PersonBox a{0, 0, 10, 10, 1.0}, b{2, 0, 10, 10, 2.0}, c{50, 50, 10, 20, 0.5};
  const std::vector<PersonBox> kept = NonMaxSuppression({a, b, c}, 0.4);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].x, 2.0f) << "by falling score: b first";
  EXPECT_FLOAT_EQ(kept[1].x, 50.0f);
}

TEST(NonMaxSuppressionTest, OverlapAtTheThresholdIsKept) {
  // IoU of a and b is 50 / 150 = 1/3 exactly: dropped only above the overlap.
  const PersonBox a{0, 0, 10, 10, 2.0}, b{5, 0, 10, 10, 1.0};
  EXPECT_EQ(NonMaxSuppression({a, b}, 1.0 / 3.0 + 1e-9).size(), 2u);
  EXPECT_EQ(NonMaxSuppression({a, b}, 0.3).size(), 1u);
}

TEST(NonMaxSuppressionTest, ChainsSuppressOnlyThroughKeptBoxes) {
  // b overlaps a and c; a and c do not overlap. b is dropped by a, so c,
  // which only b overlapped, stays.
  const PersonBox a{0, 0, 10, 10, 3.0}, b{4, 0, 10, 10, 2.0}, c{8, 0, 10, 10, 1.0};
  const std::vector<PersonBox> kept = NonMaxSuppression({c, b, a}, 0.3);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].x, 0.0f);
  EXPECT_FLOAT_EQ(kept[1].x, 8.0f);
  EXPECT_TRUE(NonMaxSuppression({}, 0.5).empty());
  // A box inside a larger one: IoU = 25 / 100.
  EXPECT_EQ(NonMaxSuppression({{0, 0, 10, 10, 1.0}, {0, 0, 5, 5, 2.0}}, 0.2).size(), 1u);
  EXPECT_EQ(NonMaxSuppression({{0, 0, 10, 10, 1.0}, {0, 0, 5, 5, 2.0}}, 0.3).size(), 2u);
}

TEST(SimulatedPeopleDetectorTest, PerfectDetectorCountsTheTruth) {
  SimulatedPeopleDetector d({0.0, 0.0}, 1);
  for (int n = 0; n < 10; ++n) EXPECT_EQ(d.Count(n), n);
}

TEST(SimulatedPeopleDetectorTest, MissesAreBinomialAndFalsePositivesPoisson) {
  SimulatedPeopleDetector d({0.2, 0.5}, 7);
  const int draws = 20000;
  double sum = 0.0, sq = 0.0;
  for (int i = 0; i < draws; ++i) {
    const int c = d.Count(5);
    sum += c;
    sq += c * c;
  }
  const double mean = sum / draws, var = sq / draws - mean * mean;
  // Binomial(5, 0.8) + Poisson(0.5): mean 4.0 + 0.5, variance 0.8 + 0.5.
  EXPECT_NEAR(mean, 4.5, 0.04);
  EXPECT_NEAR(var, 1.3, 0.06);
  SimulatedPeopleDetector none({1.0, 0.0}, 3);
  EXPECT_EQ(none.Count(8), 0);
}

TEST(SimulatedPeopleDetectorTest, SameSeedSameCounts) {
  SimulatedPeopleDetector a({0.3, 0.4}, 11), b({0.3, 0.4}, 11), c({0.3, 0.4}, 12);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const int ca = a.Count(i % 6);
    EXPECT_EQ(ca, b.Count(i % 6));
    differ += ca != c.Count(i % 6) ? 1 : 0;
  }
  EXPECT_GT(differ, 20) << "another seed gives other counts";
}

PeopleCounterConfig SimulatedCounter(double rate_hz, bool worker, double miss = 0.0, double fp = 0.0) {
  PeopleCounterConfig c;
  c.detector = PeopleDetectorKind::kSimulated;
  c.rate_hz = rate_hz;
  c.worker = worker;
  c.simulated.miss_rate = miss;
  c.simulated.false_positive_rate = fp;
  return c;
}

std::vector<int> Truth(std::size_t frames) {
  std::vector<int> truth(frames);
  for (std::size_t i = 0; i < frames; ++i) truth[i] = static_cast<int>((i * 7) % 5);
  return truth;
}

std::vector<PeopleCount> RunCounter(const PeopleCounterConfig& config, std::size_t frames, std::uint64_t seed = 5) {
  PeopleCounter counter(config, Truth(frames), seed);
  EXPECT_TRUE(counter.Reset().ok());
  std::vector<PeopleCount> out;
  const Image none;
  for (std::size_t i = 0; i < frames; ++i) {
    Expected<PeopleCount> c = counter.Process(static_cast<Timestamp>(i) * kFrame, i, none);
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    out.push_back(c.ok() ? *c : PeopleCount{});
  }
  return out;
}

TEST(PeopleCounterTest, CountLagsOneDetectorPeriod) {
  // 30 Hz camera, 5 Hz detector: a detection every 6 frames; the count in
  // force from frame 6k on is the count of frame 6(k-1).
  const std::vector<int> truth = Truth(60);
  const std::vector<PeopleCount> counts = RunCounter(SimulatedCounter(5.0, false), 60);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_FALSE(counts[i].valid) << "frame " << i;
  for (std::size_t i = 6; i < 60; ++i) {
    const std::size_t source = (i / 6 - 1) * 6;
    ASSERT_TRUE(counts[i].valid) << "frame " << i;
    EXPECT_EQ(counts[i].count, truth[source]) << "frame " << i;
    EXPECT_EQ(counts[i].stamp, static_cast<Timestamp>(source) * kFrame) << "frame " << i;
  }
}

TEST(PeopleCounterTest, RateIsHonoured) {
  for (const double rate : {1.0, 2.0, 5.0, 7.0, 10.0, 30.0, 60.0}) {
    const std::vector<PeopleCount> counts = RunCounter(SimulatedCounter(rate, false), 300);  // 10 s
    int changes = counts[0].valid ? 1 : 0;  // detections that came into force
    for (std::size_t i = 1; i < counts.size(); ++i) {
      changes += counts[i].valid && (!counts[i - 1].valid || counts[i].stamp != counts[i - 1].stamp) ? 1 : 0;
    }
    // Detections collected in 10 s: one per period, the first not yet in force;
    // at most one a frame.
    const double expected = std::min(rate, 30.0) * 10.0 - 1.0;
    EXPECT_NEAR(changes, expected, 1.0) << rate << " Hz";
  }
}

TEST(PeopleCounterTest, WorkerThreadGivesTheSameCounts) {
  const std::vector<PeopleCount> inline_counts = RunCounter(SimulatedCounter(5.0, false, 0.3, 0.4), 400, 9);
  const std::vector<PeopleCount> worker_counts = RunCounter(SimulatedCounter(5.0, true, 0.3, 0.4), 400, 9);
  ASSERT_EQ(inline_counts.size(), worker_counts.size());
  int nonzero = 0;
  for (std::size_t i = 0; i < inline_counts.size(); ++i) {
    EXPECT_EQ(inline_counts[i].valid, worker_counts[i].valid) << i;
    EXPECT_EQ(inline_counts[i].count, worker_counts[i].count) << i;
    EXPECT_EQ(inline_counts[i].stamp, worker_counts[i].stamp) << i;
    nonzero += inline_counts[i].count > 0 ? 1 : 0;
  }
  EXPECT_GT(nonzero, 100);
}

TEST(PeopleCounterTest, SimulatedDetectorWithoutTruthIsAnError) {
  PeopleCounter counter(SimulatedCounter(5.0, false), {}, 1);
  const Status s = counter.Reset();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("simulated"), std::string::npos) << s.message();
  PeopleCounter short_truth(SimulatedCounter(5.0, false), {1, 2}, 1);
  ASSERT_TRUE(short_truth.Reset().ok());
  EXPECT_FALSE(short_truth.Process(0, 5, Image{}).ok()) << "frame beyond the truth";
}

TEST(PeopleCounterTest, HogErrorsReachTheCaller) {
  PeopleCounterConfig c;
  c.rate_hz = 30.0;
  for (const bool worker : {false, true}) {
    c.worker = worker;
    PeopleCounter counter(c, {}, 1);
    ASSERT_TRUE(counter.Reset().ok());
    Image bad;
    bad.width = 64;
    bad.height = 128;
    bad.channels = 1;
    bad.type = PixelType::kF32;
    bad.data.resize(64 * 128 * 4);
    EXPECT_TRUE(counter.Process(0, 0, bad).ok()) << "handed over, not yet run";
    EXPECT_FALSE(counter.Process(kFrame, 1, bad).ok()) << "the first detection's error comes with its count";
    EXPECT_GE(counter.DetectorSeconds(), 0.0);
  }
}

TEST(PeopleCounterConfigTest, FieldsReachTheNestedDetectors) {
  PeopleCounterConfig c;
  ConfigView view = Bind("people", c);
  ASSERT_TRUE(view.SetFromText("detector", "simulated").ok());
  EXPECT_EQ(c.detector, PeopleDetectorKind::kSimulated);
  ASSERT_TRUE(view.SetFromText("simulated.miss_rate", "0.25").ok());
  EXPECT_DOUBLE_EQ(c.simulated.miss_rate, 0.25);
  ASSERT_TRUE(view.SetFromText("hog.upscale", "1.5").ok());
  EXPECT_DOUBLE_EQ(c.hog.upscale, 1.5);
  EXPECT_FALSE(view.SetFromText("rate", "0").ok());
  c.hog.win_stride_px = 12;
  EXPECT_FALSE(ValidateConfig(c, "people").ok());
}

}  // namespace
}  // namespace locstudio
