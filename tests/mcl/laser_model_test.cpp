#include "engine/mcl/laser_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/mcl/beam_model.h"
#include "engine/mcl/likelihood_field_model.h"
#include "engine/mcl/scan_beams.h"

namespace locstudio {
namespace {

// 2 m x 2 m of free cells at 0.1 m with one obstacle cell (10, 10), whose
// centre is (1.05, 1.05) in the grid frame.
OccupancyGrid OneObstacle(const Pose2& origin = Pose2()) {
  OccupancyGrid g(20, 20, 0.1, origin, OccupancyGrid::kFree);
  g.Set(10, 10, OccupancyGrid::kOccupied);
  return g;
}

// Three beams at -90, 0, +90 deg: 10 m (max range: no return), 0.4 m, 0.3 m.
LaserScan ThreeBeams(const Pose2& T_base_laser = Pose2()) {
  LaserScan s;
  s.angle_min_rad = static_cast<float>(-M_PI / 2);
  s.angle_increment_rad = static_cast<float>(M_PI / 2);
  s.range_min_m = 0.05f;
  s.range_max_m = 10.0f;
  s.ranges_m = {10.0f, 0.4f, 0.3f};
  s.T_base_laser = T_base_laser;
  return s;
}

LaserModelConfig Nav2Defaults() {
  LaserModelConfig c;
  c.laser_model_type = LaserModelType::kLikelihoodField;  // nav2's default model (ours is the product)
  c.max_beams = 3;
  return c;  // z_hit 0.5, z_rand 0.5, sigma 0.2, max_dist 2.0
}

double Cube(double v) { return v * v * v; }

// From (0.55, 1.05) facing +x: the 0.4 m beam ends at (0.95, 1.05), 0.1 m
// from the obstacle centre; the 0.3 m beam (+90 deg) ends at (0.55, 1.35),
// sqrt(0.5^2 + 0.3^2) m from it; the max-range beam is skipped (nav2).
double HandComputedLikelihoodField(double range_max) {
  const double denom = 2.0 * 0.2 * 0.2;
  const double pz1 = 0.5 * std::exp(-(0.1 * 0.1) / denom) + 0.5 / range_max;
  const double pz2 = 0.5 * std::exp(-(0.34) / denom) + 0.5 / range_max;
  return 1.0 + Cube(pz1) + Cube(pz2);
}

TEST(LikelihoodFieldTest, HandComputedBeamsWithMaxRangeSkipped) {
  const OccupancyGrid g = OneObstacle();
  LikelihoodFieldModel model(g, Nav2Defaults());
  EXPECT_EQ(model.SetScan(ThreeBeams()), 2u);
  EXPECT_NEAR(model.Likelihood(Pose2(0.55, 1.05, 0.0)), HandComputedLikelihoodField(10.0), 1e-6);
  EXPECT_NEAR(model.BeamProbability(0.1), 0.5 * std::exp(-0.125) + 0.05, 1e-12);
}

TEST(LikelihoodFieldTest, LaserMountAndRotatedGridOriginAreApplied) {
  // The same geometry with the laser 0.1 m ahead of the base ...
  const OccupancyGrid g = OneObstacle();
  LikelihoodFieldModel mounted(g, Nav2Defaults());
  mounted.SetScan(ThreeBeams(Pose2(0.1, 0.0, 0.0)));
  EXPECT_NEAR(mounted.Likelihood(Pose2(0.45, 1.05, 0.0)), HandComputedLikelihoodField(10.0), 1e-6);
  // ... and in a grid whose origin is turned by 90 deg and shifted.
  const Pose2 origin(3.0, 1.0, M_PI / 2);
  const OccupancyGrid turned = OneObstacle(origin);
  LikelihoodFieldModel rotated(turned, Nav2Defaults());
  rotated.SetScan(ThreeBeams());
  EXPECT_NEAR(rotated.Likelihood(origin * Pose2(0.55, 1.05, 0.0)), HandComputedLikelihoodField(10.0), 1e-6);
  // Weigh() multiplies the weights by the same value.
  std::vector<PoseSample> p = {{origin * Pose2(0.55, 1.05, 0.0), 0.5}};
  EXPECT_NEAR(rotated.Weigh(p), 0.5 * HandComputedLikelihoodField(10.0), 1e-6);
}

TEST(LikelihoodFieldTest, LaserMaxRangeTurnsLongReadingsIntoNoReturns) {
  const OccupancyGrid g = OneObstacle();
  LaserModelConfig c = Nav2Defaults();
  c.laser_max_range = 0.35;  // the 0.4 m reading is now a no-return
  LikelihoodFieldModel model(g, c);
  EXPECT_EQ(model.SetScan(ThreeBeams()), 1u);
  const double pz2 = 0.5 * std::exp(-0.34 / 0.08) + 0.5 / 0.35;
  EXPECT_NEAR(model.Likelihood(Pose2(0.55, 1.05, 0.0)), 1.0 + Cube(pz2), 1e-5);
}

TEST(LikelihoodFieldTest, EndpointsOffTheGridScoreTheMaxDistance) {
  const OccupancyGrid g = OneObstacle();
  LikelihoodFieldModel model(g, Nav2Defaults());
  model.SetScan(ThreeBeams());
  const double far = Cube(0.5 * std::exp(-4.0 / 0.08) + 0.05);
  EXPECT_NEAR(model.Likelihood(Pose2(50.0, 50.0, 0.0)), 1.0 + 2.0 * far, 1e-9);
}

TEST(LikelihoodFieldProbTest, HandComputedProductOfTheBeams) {
  const OccupancyGrid g = OneObstacle();
  LaserModelConfig c = Nav2Defaults();
  c.laser_model_type = LaserModelType::kLikelihoodFieldProb;
  auto model = MakeLaserModel(g, c);
  EXPECT_EQ(model->SetScan(ThreeBeams()), 2u);
  const double denom = 2.0 * 0.2 * 0.2;
  const double pz1 = 0.5 * std::exp(-(0.1 * 0.1) / denom) + 0.05;
  const double pz2 = 0.5 * std::exp(-(0.34) / denom) + 0.05;
  EXPECT_NEAR(model->Likelihood(Pose2(0.55, 1.05, 0.0)), pz1 * pz2, 1e-6);
  // Weigh keeps the ratio of the products and returns the weighted
  // per-beam geometric mean likelihood.
  const Pose2 good(0.55, 1.05, 0.0), bad(0.55, 0.45, 0.0);
  const double l_good = model->Likelihood(good), l_bad = model->Likelihood(bad);
  ASSERT_GT(l_good, l_bad);
  std::vector<PoseSample> p = {{good, 0.5}, {bad, 0.5}};
  const double mean = model->Weigh(p);
  EXPECT_NEAR(p[1].weight / p[0].weight, l_bad / l_good, 1e-6);
  EXPECT_NEAR(mean, 0.5 * std::sqrt(l_good) + 0.5 * std::sqrt(l_bad), 1e-6);
}

TEST(LikelihoodFieldProbTest, ManyBeamsDoNotUnderflowTheWeights) {
  // 2000 beams all far from the obstacle: the product is ~1e-5000, but the
  // weights are rescaled by the best particle, so they stay comparable.
  OccupancyGrid g(200, 200, 0.1, Pose2(), OccupancyGrid::kFree);
  g.Set(100, 100, OccupancyGrid::kOccupied);
  LaserModelConfig c;
  c.laser_model_type = LaserModelType::kLikelihoodFieldProb;
  c.max_beams = 2000;
  LaserScan s;
  s.angle_min_rad = 0.0f;
  s.angle_increment_rad = static_cast<float>(1e-4);
  s.range_max_m = 30.0f;
  s.ranges_m.assign(2000, 5.0f);
  auto model = MakeLaserModel(g, c);
  model->SetScan(s);
  std::vector<PoseSample> p = {{Pose2(2.0, 2.0, 0.0), 1.0}, {Pose2(2.0, 2.1, 0.0), 1.0}};
  model->Weigh(p);
  EXPECT_TRUE(std::isfinite(p[0].weight) && std::isfinite(p[1].weight));
  EXPECT_GT(std::max(p[0].weight, p[1].weight), 0.99);  // the best particle keeps weight 1
}

TEST(LikelihoodFieldProbTest, BeamSkippingDropsBeamsMostParticlesDisagreeWith) {
  // A wall along x = 2 m; two beams: one to the wall (all particles agree),
  // one ending in free space 1.2 m from any obstacle (an unmapped person).
  OccupancyGrid g(40, 40, 0.1, Pose2(), OccupancyGrid::kFree);
  for (int y = 0; y < 40; ++y) g.Set(20, y, OccupancyGrid::kOccupied);
  LaserScan s;
  s.angle_min_rad = 0.0f;
  s.angle_increment_rad = static_cast<float>(M_PI / 2);
  s.range_max_m = 10.0f;
  s.ranges_m = {1.0f, 0.3f};  // from (1.05, 1.0): the wall at 1 m ahead; 0.3 m to the left
  LaserModelConfig c;
  c.laser_model_type = LaserModelType::kLikelihoodFieldProb;
  c.max_beams = 2;
  c.do_beamskip = true;
  auto skipping = MakeLaserModel(g, c);
  c.do_beamskip = false;
  auto plain = MakeLaserModel(g, c);
  skipping->SetScan(s);
  plain->SetScan(s);
  // Particles along y: every one puts beam 0 on the wall, none puts beam 1
  // near it, so beam 1 is skipped and their weights are equal.
  std::vector<PoseSample> a, b;
  for (int i = 0; i < 10; ++i) a.push_back({Pose2(1.05, 1.0 + 0.1 * i, 0.0), 1.0});
  b = a;
  skipping->Weigh(a);
  plain->Weigh(b);
  for (const auto& q : a) EXPECT_NEAR(q.weight, a[0].weight, 1e-9);
  // Without skipping beam 1 counts, and it is the same for all of them too,
  // but with an error threshold of 0.4 (more than 40 % of the beams would be
  // skipped) every beam is used again: the weights equal the plain model's.
  c.do_beamskip = true;
  c.beam_skip_error_threshold = 0.4;
  auto fallback = MakeLaserModel(g, c);
  fallback->SetScan(s);
  std::vector<PoseSample> f = a;
  for (auto& q : f) q.weight = 1.0;
  const double mean_f = fallback->Weigh(f);
  std::vector<PoseSample> b2 = f;
  for (auto& q : b2) q.weight = 1.0;
  const double mean_b = plain->Weigh(b2);
  EXPECT_NEAR(mean_f, mean_b, 1e-9);
  // And the skipping model's mean likelihood is that of beam 0 alone, whose
  // endpoint (2.05, 1.0) lies in a wall cell: pz = z_hit + z_rand / 10 m.
  std::vector<PoseSample> one = {{Pose2(1.05, 1.0, 0.0), 1.0}};
  const double pz_wall = 0.5 + 0.05;
  EXPECT_NEAR(skipping->Weigh(one), pz_wall, 1e-4);
}

TEST(ScanBeamsTest, MaxBeamsSpreadsEvenlyIncludingBothEnds) {
  LaserScan s;
  s.angle_min_rad = -1.0f;
  s.angle_increment_rad = 0.01f;
  s.range_max_m = 10.0f;
  for (int i = 0; i < 181; ++i) s.ranges_m.push_back(1.0f + 0.01f * static_cast<float>(i));
  ScanBeams b;
  b.Prepare(s, -1, -1, 60);
  ASSERT_EQ(b.size(), 60u);
  EXPECT_NEAR(b.range().front(), 1.0, 1e-6);
  EXPECT_NEAR(b.range().back(), 2.8, 1e-6);
  for (std::size_t j = 1; j < b.size(); ++j) {
    const double step = b.bearing()[j] - b.bearing()[j - 1];
    EXPECT_NEAR(step, 180.0 / 59.0 * 0.01, 0.0101) << j;  // 3 or 4 whole beams
  }
  b.Prepare(s, -1, -1, 0, 10);  // every 10th beam
  EXPECT_EQ(b.size(), 19u);
  b.Prepare(s, -1, -1, 1000);  // more than the scan has
  EXPECT_EQ(b.size(), 181u);
}

TEST(BeamModelTest, HandComputedMixture) {
  const OccupancyGrid g = OneObstacle();
  BeamModel model(g, Nav2Defaults());
  model.SetScan(ThreeBeams());
  const double denom = 2.0 * 0.2 * 0.2;
  // -90 deg: a no-return and nothing in the way (the ray leaves the grid):
  // z = z* = range_max -> z_hit + z_max.
  const double pz0 = 0.5 + 0.05;
  // 0 deg: 0.4 m read, the obstacle's face is at 0.45 m: hit + short + rand.
  const double pz1 = 0.5 * std::exp(-(0.05 * 0.05) / denom) + 0.05 * 0.1 * std::exp(-0.1 * 0.4) + 0.5 / 10.0;
  // +90 deg: 0.3 m read, nothing expected within range: short + rand.
  const double pz2 = 0.5 * std::exp(-(9.7 * 9.7) / denom) + 0.05 * 0.1 * std::exp(-0.1 * 0.3) + 0.5 / 10.0;
  EXPECT_NEAR(model.Likelihood(Pose2(0.55, 1.05, 0.0)), 1.0 + Cube(pz0) + Cube(pz1) + Cube(pz2),
              1e-7);  // float readings
}

TEST(LaserModelTest, FactoryAndValidation) {
  const OccupancyGrid g = OneObstacle();
  LaserModelConfig c;
  EXPECT_NE(dynamic_cast<LikelihoodFieldModel*>(MakeLaserModel(g, c).get()), nullptr);
  c.laser_model_type = LaserModelType::kBeam;
  EXPECT_NE(dynamic_cast<BeamModel*>(MakeLaserModel(g, c).get()), nullptr);
  EXPECT_TRUE(ValidateLaserModel(c).ok());
  c.laser_z_hit = c.laser_z_short = c.laser_z_max = c.laser_z_rand = 0.0;
  EXPECT_FALSE(ValidateLaserModel(c).ok());
  c = LaserModelConfig{};
  c.laser_min_range = 5.0;
  c.laser_max_range = 4.0;
  EXPECT_NE(ValidateLaserModel(c).message().find("laser_min_range"), std::string::npos);
  EXPECT_TRUE(ValidateFilterMap(&g, "amcl").ok());
  EXPECT_FALSE(ValidateFilterMap(nullptr, "amcl").ok());
  const OccupancyGrid huge(40000, 30000, 0.01, Pose2(), OccupancyGrid::kUnknown);  // 1.2e9 cells
  EXPECT_NE(ValidateFilterMap(&huge, "amcl").message().find("2^30"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
