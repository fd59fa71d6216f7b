// study.yaml and its points: the strict reader (errors at file:line), the
// four sampling methods checked by what defines each (a grid's product, a
// list's zip, a Latin hypercube's one draw per stratum, random draws inside
// the range), their determinism, and shards that partition the points.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "engine/core/parse.h"
#include "engine/study/study_file.h"
#include "engine/study/study_points.h"
#include "tests/study/study_fixture.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

std::string ProjectYaml() { return testing::StudyProjectYaml(LOCSTUDIO_STUDY_TEST_SOURCE_DIR); }

struct Fixture {
  testing::TempDir dir;
  Fixture() { testing::WriteText(dir.File("project.yaml"), ProjectYaml()); }
  Expected<Study> Parse(const std::string& body) {
    const std::string file = dir.File("study.yaml");
    testing::WriteText(file, "schema_version: 1\nname: s\nproject: project.yaml\n" + body);
    return LoadStudy(file, *testing::Registry());
  }
};

void ExpectError(const Expected<Study>& s, int line, const std::string& part) {
  ASSERT_FALSE(s.ok());
  const std::string m = s.status().message();
  EXPECT_NE(m.find("study.yaml:" + std::to_string(line) + ":"), std::string::npos) << m;
  EXPECT_NE(m.find(part), std::string::npos) << m;
}

TEST(StudyFileTest, ReadsEveryPart) {
  Fixture f;
  auto s = f.Parse(
      "pipelines: [amcl]\n"
      "sampling: {method: lhs, points: 12, seed: 5}\n"
      "parameters:\n"
      "  amcl.laser_z_hit: {range: [0.5, 0.95]}\n"
      "  amcl.laser_sigma_hit: {range: [0.05, 0.4], log: true}\n"
      "  amcl.max_particles: {values: [200, 400]}\n"
      "seeds: 1-3\n"
      "metrics: [ate, cpu_per_update]\n"
      "objectives: [{metric: ate, goal: min}, {metric: cpu_per_update}]\n");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->name, "s");
  ASSERT_EQ(s->projects.size(), 1u);
  EXPECT_EQ(s->projects[0], f.dir.File("project.yaml"));
  EXPECT_EQ(s->method, SamplingMethod::kLhs);
  EXPECT_EQ(s->points, 12);
  EXPECT_EQ(s->sampling_seed, 5u);
  EXPECT_EQ(s->seeds, (std::vector<int>{1, 2, 3}));
  ASSERT_EQ(s->parameters.size(), 3u);
  EXPECT_EQ(s->parameters[0].Name(), "amcl.laser_z_hit");
  EXPECT_TRUE(s->parameters[1].log);
  EXPECT_TRUE(s->parameters[2].integer);
  EXPECT_EQ(s->parameters[2].values, (std::vector<std::string>{"200", "400"}));
  ASSERT_EQ(s->objectives.size(), 2u);
  EXPECT_TRUE(s->objectives[1].minimize);
  EXPECT_EQ(s->sha256.size(), 64u);
}

TEST(StudyFileTest, ErrorsNameTheFileAndLine) {
  Fixture f;
  ExpectError(f.Parse("pipelines: [amcl]\nparameters: {amcl.laser_z_hit: {values: [0.5]}}\ncolour: red\n"), 6,
              "unknown key 'colour'");
  ExpectError(f.Parse("pipelines: [amcl, emcl2]\nparameters: {amcl.laser_z_hit: {values: [0.5]}}\n"), 4,
              "has no pipeline 'emcl2'");
  ExpectError(f.Parse("pipelines: [amcl]\nparameters:\n  amcl.laser_z_hot: {values: [0.5]}\n"), 6,
              "no studied pipeline (amcl) has the parameter 'amcl.laser_z_hot'");
  ExpectError(f.Parse("pipelines: [amcl]\nparameters:\n  amcl.laser_z_hit: {values: [0.5, 1.5]}\n"), 6,
              "amcl.laser_z_hit = 1.5");
  ExpectError(f.Parse("pipelines: [amcl]\nparameters:\n  amcl.max_particles: {values: [many]}\n"), 6,
              "amcl.max_particles = many");
  ExpectError(f.Parse("pipelines: [amcl]\nparameters:\n  amcl.laser_z_hit: {range: [0.2, 0.9]}\n"), 6,
              "a grid over a range needs steps");
  ExpectError(f.Parse("pipelines: [amcl]\nsampling: {method: list}\nparameters:\n"
                      "  amcl.laser_z_hit: {values: [0.5, 0.6]}\n  amcl.laser_z_rand: {values: [0.1]}\n"),
              8, "1 values where the other lists have 2");
  ExpectError(f.Parse("pipelines: [amcl]\nsampling: {method: lhs}\nparameters:\n  amcl.laser_z_hit: {range: [0, 1]}\n"),
              5, "lhs needs how many points");
  ExpectError(f.Parse("pipelines: [amcl]\nsampling: {method: sobol}\nparameters: {amcl.laser_z_hit: {values: [1]}}\n"),
              5, "expected grid, list, random or lhs");
  ExpectError(f.Parse("pipelines: [amcl]\nseeds: [1, 2, 1]\nparameters: {amcl.laser_z_hit: {values: [1]}}\n"), 5,
              "seed 1 is listed twice");
  ExpectError(f.Parse("pipelines: [amcl]\nmetrics: [ate, speed]\nparameters: {amcl.laser_z_hit: {values: [1]}}\n"), 5,
              "unknown metric 'speed'");
  ExpectError(f.Parse("pipelines: [amcl]\nparameters:\n  amcl.laser_z_hit: {range: [0.9, 0.2], steps: 3}\n"), 6,
              "expected low <= high");
  ExpectError(f.Parse("pipelines: [amcl]\nparameters:\n  amcl.laser_z_hit: {range: [0.5, 2.0], steps: 3}\n"), 6,
              "outside the field's own range");
  ExpectError(f.Parse("pipelines: [amcl]\n"), 1, "parameters: missing");
}

TEST(StudyFileTest, AParameterWithoutRangeSpansItsField) {
  Fixture f;
  auto s = f.Parse(
      "pipelines: [amcl]\nsampling: {method: random, points: 50}\nparameters:\n"
      "  amcl.laser_z_hit: {}\n  amcl.laser_model_type: {}\n");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_TRUE(s->parameters[0].has_range);
  EXPECT_EQ(s->parameters[0].low, 0.0);
  EXPECT_EQ(s->parameters[0].high, 1.0);
  EXPECT_GE(s->parameters[1].values.size(), 2u);  // a choice field: its choices
}

Study TwoParameterStudy(SamplingMethod method, int points) {
  Study s;
  s.name = "t";
  s.method = method;
  s.points = points;
  s.sampling_seed = 11;
  StudyParameter a;
  a.section = "amcl", a.key = "laser_z_hit", a.has_range = true, a.low = 0.5, a.high = 0.9, a.steps = 3;
  StudyParameter b;
  b.section = "amcl", b.key = "max_particles", b.integer = true;
  b.values = {"100", "200"};
  s.parameters = {a, b};
  return s;
}

TEST(StudyPointsTest, AGridIsTheProductInOrder) {
  auto points = MakeStudyPoints(TwoParameterStudy(SamplingMethod::kGrid, 0));
  ASSERT_TRUE(points.ok());
  ASSERT_EQ(points->size(), 6u);
  EXPECT_EQ((*points)[0].Label(), "amcl.laser_z_hit=0.5, amcl.max_particles=100");
  EXPECT_EQ((*points)[1].Label(), "amcl.laser_z_hit=0.5, amcl.max_particles=200");
  EXPECT_EQ((*points)[2].Label(), "amcl.laser_z_hit=0.7, amcl.max_particles=100");
  EXPECT_EQ((*points)[5].Label(), "amcl.laser_z_hit=0.9, amcl.max_particles=200");
  for (std::size_t i = 0; i < points->size(); ++i) EXPECT_EQ((*points)[i].index, static_cast<int>(i));
}

TEST(StudyPointsTest, RangesAreSpacedEvenlyOrInTheLogarithmAndIntegersRounded) {
  StudyParameter p;
  p.has_range = true, p.low = 0.01, p.high = 1.0, p.log = true;
  EXPECT_EQ(RangeValue(p, 0.5), "0.1");
  EXPECT_EQ(RangeValue(p, 0.0), "0.01");
  EXPECT_EQ(RangeValue(p, 1.0), "1");
  p.log = false, p.low = 100, p.high = 2000, p.integer = true;
  EXPECT_EQ(RangeValue(p, 0.5), "1050");
  EXPECT_EQ(RangeValue(p, 1.0 / 3.0), "733");
  EXPECT_EQ(RangeValue(p, 2.0), "2000");  // clamped
}

TEST(StudyPointsTest, ALatinHypercubeUsesEveryStratumOnce) {
  Study s = TwoParameterStudy(SamplingMethod::kLhs, 40);
  auto points = MakeStudyPoints(s);
  ASSERT_TRUE(points.ok());
  ASSERT_EQ(points->size(), 40u);
  std::set<int> strata;
  std::multiset<std::string> particle_values;
  for (const StudyPoint& p : *points) {
    const double v = *ParseDouble(p.values[0].second);
    ASSERT_GE(v, 0.5);
    ASSERT_LE(v, 0.9);
    strata.insert(std::min(39, static_cast<int>((v - 0.5) / 0.4 * 40.0)));
    particle_values.insert(p.values[1].second);
  }
  // %.6g keeps the draw inside its stratum but for one at a stratum's edge.
  EXPECT_GE(strata.size(), 39u);
  EXPECT_EQ(particle_values.count("100"), 20u);  // a list: its values in equal shares
  EXPECT_EQ(particle_values.count("200"), 20u);
  auto again = MakeStudyPoints(s);
  ASSERT_TRUE(again.ok());
  for (std::size_t i = 0; i < points->size(); ++i) EXPECT_EQ((*points)[i].values, (*again)[i].values);
  s.sampling_seed = 12;
  auto other = MakeStudyPoints(s);
  ASSERT_TRUE(other.ok());
  EXPECT_NE((*points)[0].values, (*other)[0].values);
}

TEST(StudyPointsTest, RandomDrawsStayInTheRangeAndListsZip) {
  auto random = MakeStudyPoints(TwoParameterStudy(SamplingMethod::kRandom, 100));
  ASSERT_TRUE(random.ok());
  double lo = 1, hi = 0;
  for (const StudyPoint& p : *random) {
    const double v = *ParseDouble(p.values[0].second);
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  EXPECT_GE(lo, 0.5);
  EXPECT_LE(hi, 0.9);
  EXPECT_LT(lo, 0.55);  // 100 uniform draws cover the range
  EXPECT_GT(hi, 0.85);
  Study list = TwoParameterStudy(SamplingMethod::kList, 0);
  list.parameters[0].has_range = false;
  list.parameters[0].values = {"0.6", "0.8"};
  auto zipped = MakeStudyPoints(list);
  ASSERT_TRUE(zipped.ok());
  ASSERT_EQ(zipped->size(), 2u);
  EXPECT_EQ((*zipped)[1].Label(), "amcl.laser_z_hit=0.8, amcl.max_particles=200");
}

TEST(StudyPointsTest, ShardsPartitionThePointsAndRunsComeInStudyOrder) {
  for (int n : {1, 3, 4}) {
    std::vector<int> owner(10, 0);
    for (int i = 1; i <= n; ++i) {
      for (int p = 0; p < 10; ++p) owner[static_cast<std::size_t>(p)] += InShard(p, i, n) ? 1 : 0;
    }
    for (int c : owner) EXPECT_EQ(c, 1) << n;
  }
  EXPECT_TRUE(ParseShard("2/4").ok());
  EXPECT_EQ(ParseShard("2/4")->first, 2);
  for (const char* bad : {"0/4", "5/4", "2", "a/b", "1/0"}) EXPECT_FALSE(ParseShard(bad).ok()) << bad;
  Study s = TwoParameterStudy(SamplingMethod::kGrid, 0);
  s.projects = {"a.yaml", "b.yaml"};
  s.pipelines = {"amcl", "mcl"};
  s.seeds = {7, 8};
  auto points = MakeStudyPoints(s);
  ASSERT_TRUE(points.ok());
  const std::vector<StudyRun> runs = StudyRuns(s, *points);
  ASSERT_EQ(runs.size(), 2u * 2u * 6u * 2u);
  EXPECT_EQ(runs[0].project, 0);
  EXPECT_EQ(runs[0].seed, 7);
  EXPECT_EQ(runs[1].pipeline, "mcl");
  EXPECT_EQ(runs[2].point, 1);
  EXPECT_EQ(runs[12].seed, 8);
  EXPECT_EQ(runs[24].project, 1);
}

// The example the README runs: it loads against the project it names,
// and its Latin hypercube has at least 20 points inside the ranges it gives.
TEST(StudyFileTest, TheExampleStudyLoads) {
  const std::string path =
      (std::filesystem::path(LOCSTUDIO_STUDY_TEST_SOURCE_DIR) / "projects/dynamic-corridor/study.yaml").string();
  auto s = LoadStudy(path, *testing::Registry());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->method, SamplingMethod::kLhs);
  auto points = MakeStudyPoints(*s);
  ASSERT_TRUE(points.ok());
  EXPECT_GE(points->size(), 20u);
  for (const StudyPoint& p : *points) {
    ASSERT_EQ(p.values.size(), s->parameters.size());
    const double particles = *ParseDouble(p.values[2].second);
    EXPECT_GE(particles, 500.0);
    EXPECT_LE(particles, 4000.0);
    EXPECT_EQ(particles, std::floor(particles));  // an integer field
  }
}

TEST(StudyFileTest, SeedListsTakeNumbersAndRanges) {
  auto s = ParseSeedList({"1-3,7", "9"}, "seeds");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(*s, (std::vector<int>{1, 2, 3, 7, 9}));
  EXPECT_FALSE(ParseSeedList({"3-1"}, "seeds").ok());
  EXPECT_FALSE(ParseSeedList({"-2"}, "seeds").ok());
  EXPECT_FALSE(ParseSeedList({}, "seeds").ok());
}

}  // namespace
}  // namespace locstudio
