// param_sets.yaml (engine/project/parameter_sets.h): round trip through the
// writer (values that YAML would misread, per-pipeline seeds), strict
// errors with file:line against the project's pipelines, fuzzed variants,
// and applying a set to a project's pipelines.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/config_io.h"
#include "engine/core/parse.h"
#include "engine/project/parameter_sets.h"
#include "engine/project/pipeline_run.h"
#include "tests/testing/mutations.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"
#include "tests/testing/yaml_values.h"

namespace locstudio {
namespace {

std::vector<PipelineSpec> Pipelines() {
  std::vector<PipelineSpec> specs(3);
  specs[0].name = "amcl";
  specs[0].pipeline = "amcl";
  specs[1].name = "emcl2: wide";
  specs[1].pipeline = "emcl2";
  specs[1].seed = 5;
  specs[1].Set("emcl2", "num_particles", "900");
  specs[2].name = "odom";
  specs[2].pipeline = "lidar_odom";
  return specs;
}

std::vector<ParameterSet> TwoSets() {
  ParameterSet a;
  a.name = "fewer particles";
  a.seed = 7;
  a.seeds["odom"] = 3;
  a.assignments["amcl"] = {"amcl.max_particles=1500", "amcl.laser_z_hit=0.9"};
  ParameterSet b;
  b.name = "Null";  // a name YAML would read as null unless quoted
  b.assignments["emcl2: wide"] = {"emcl2.num_particles=300"};
  return {a, b};
}

Expected<std::vector<ParameterSet>> Parse(const std::string& text, const std::string& file = "sets.yaml") {
  return ParseParameterSets(text, file, Pipelines(), *testing::Registry());
}

TEST(ParameterSetsFile, RoundTripsThroughAnAtomicWrite) {
  testing::TempDir tmp;
  const std::string path = tmp.File(kParameterSetsFile);
  ASSERT_TRUE(WriteParameterSets(path, TwoSets()).ok());
  auto back = ReadParameterSets(path, Pipelines(), *testing::Registry());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, TwoSets());
  EXPECT_EQ((*back)[0].SeedOf("odom"), 3u);
  EXPECT_EQ((*back)[0].SeedOf("amcl"), 7u);
}

TEST(ParameterSetsFile, NamesThatYamlWouldMisreadComeBackAsWritten) {
  std::vector<ParameterSet> sets;
  for (const std::string& v : testing::AwkwardYamlStrings()) {
    if (v.empty()) continue;  // a set needs a name
    ParameterSet s;
    s.name = v;
    s.seed = sets.size();
    s.assignments["amcl"] = {"amcl.laser_model_type=beam"};
    s.assignments["odom"] = {};
    sets.push_back(s);
  }
  const std::string yaml = ParameterSetsToYaml(sets);
  auto back = Parse(yaml);
  ASSERT_TRUE(back.ok()) << back.status().message() << "\n" << yaml;
  EXPECT_EQ(*back, sets) << yaml;
  auto none = Parse(ParameterSetsToYaml({}));
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST(ParameterSetsFile, NestedParametersReadAsMappingsOrDottedKeys) {
  const std::string head = "schema_version: 1\nsets:\n  - name: a\n    params:\n      amcl:\n";
  auto nested = Parse(head +
                      "        amcl:\n          lidar_odom: {search: {linear_window: 0.3}}\n"
                      "          motion_source: lidar_odom\n");
  ASSERT_TRUE(nested.ok()) << nested.status().message();
  ASSERT_EQ(nested->size(), 1u);
  EXPECT_EQ((*nested)[0].assignments.at("amcl"),
            (std::vector<std::string>{"amcl.lidar_odom.search.linear_window=0.3", "amcl.motion_source=lidar_odom"}));
  auto twice = Parse(head +
                     "        amcl.lidar_odom.search.linear_window: 0.3\n"
                     "        amcl: {lidar_odom: {search: {linear_window: 0.4}}}\n");
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.status().message().find("sets.yaml:7: duplicate key"), std::string::npos) << twice.status().message();
  // Applied to the project's pipelines, the nested value is the embedded odometry's.
  std::vector<PipelineSpec> specs = Pipelines();
  ASSERT_TRUE(ApplyParameterSet((*nested)[0], &specs).ok());
  ASSERT_EQ(specs[0].params.size(), 2u);
  EXPECT_EQ(specs[0].params[0].section, "amcl");
  EXPECT_EQ(specs[0].params[0].key, "lidar_odom.search.linear_window");
  auto factory = testing::Registry()->MakeFactory("amcl");
  ASSERT_TRUE(factory.ok());
  std::vector<ConfigView> views = (*factory)->Parameters();
  ASSERT_TRUE(ApplyParameters(specs[0].params, views).ok());
}

TEST(ParameterSetsFile, AMissingFileIsNoSets) {
  testing::TempDir tmp;
  auto sets = ReadParameterSets(tmp.File("nothing.yaml"), Pipelines(), *testing::Registry());
  ASSERT_TRUE(sets.ok());
  EXPECT_TRUE(sets->empty());
}

TEST(ParameterSetsFile, BadValuesAreErrorsNamingFileAndLine) {
  const std::string head = "schema_version: 1\nsets:\n  - name: a\n    params:\n      amcl:\n";
  auto out_of_range = Parse(head + "        amcl.max_particles: -5\n");
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_NE(out_of_range.status().message().find("sets.yaml:6"), std::string::npos) << out_of_range.status().message();
  EXPECT_NE(out_of_range.status().message().find("max_particles"), std::string::npos);
  auto unknown_key = Parse(head + "        amcl.no_such_key: 1\n");
  ASSERT_FALSE(unknown_key.ok());
  EXPECT_NE(unknown_key.status().message().find("sets.yaml:6"), std::string::npos) << unknown_key.status().message();
  // Pipelines are the project's, by name: the registry name of one that is
  // not in the project is unknown.
  auto unknown_pipeline = Parse("sets:\n  - name: a\n    params: {mcl: {}}\n");
  ASSERT_FALSE(unknown_pipeline.ok());
  EXPECT_NE(unknown_pipeline.status().message().find("sets.yaml:3"), std::string::npos)
      << unknown_pipeline.status().message();
  EXPECT_NE(unknown_pipeline.status().message().find("no pipeline 'mcl'"), std::string::npos);
  auto unknown_seed = Parse("sets:\n  - name: a\n    seeds: {nope: 2}\n");
  ASSERT_FALSE(unknown_seed.ok());
  EXPECT_NE(unknown_seed.status().message().find("sets.yaml:3"), std::string::npos) << unknown_seed.status().message();
  auto duplicate = Parse("sets:\n  - {name: a}\n  - {name: a}\n");
  ASSERT_FALSE(duplicate.ok());
  EXPECT_NE(duplicate.status().message().find("sets.yaml:3: sets: duplicate name 'a'"), std::string::npos)
      << duplicate.status().message();
  EXPECT_FALSE(Parse("sets:\n  - {name: a, colour: red}\n").ok());
  EXPECT_FALSE(Parse("sets:\n  - {name: a, seed: -1}\n").ok());
  EXPECT_FALSE(Parse("schema_version: 2\n").ok());
}

TEST(ParameterSetsFile, FuzzedVariantsGiveSetsOrAnErrorNamingTheFile) {
  const std::string valid = ParameterSetsToYaml(TwoSets());
  int variants = 0, errors = 0;
  for (std::uint64_t seed = 5; seed <= 7; ++seed) {
    for (const auto& m : testing::Mutate(valid, seed)) {
      auto sets = Parse(m.text, "fuzz.yaml");
      ++variants;
      if (!sets.ok()) {
        ++errors;
        EXPECT_EQ(sets.status().message().rfind("fuzz.yaml", 0), 0u) << m.name << ": " << sets.status().message();
        continue;
      }
      // Accepted: named sets whose every value applies to the project's
      // pipelines and is finite and in range.
      for (const ParameterSet& set : *sets) {
        EXPECT_FALSE(set.name.empty()) << m.name;
        std::vector<PipelineSpec> specs = Pipelines();
        ASSERT_TRUE(ApplyParameterSet(set, &specs).ok()) << m.name;
        for (const PipelineSpec& spec : specs) {
          auto factory = testing::Registry()->MakeFactory(spec.pipeline);
          ASSERT_TRUE(factory.ok());
          std::vector<ConfigView> views = (*factory)->Parameters();
          for (const ParamSetting& p : spec.params) {
            const auto number = ParseDouble(p.value);
            EXPECT_TRUE(!number || std::isfinite(*number)) << m.name << ": " << p.key << "=" << p.value;
            EXPECT_TRUE(ApplyOverride(p.section + "." + p.key + "=" + p.value, views).ok()) << m.name;
          }
          for (const ConfigView& v : views)
            EXPECT_TRUE(v.CheckRanges().ok()) << m.name << ": " << v.CheckRanges().message();
        }
      }
    }
  }
  EXPECT_GT(errors, variants / 4);  // the mutations do reach the checks
  EXPECT_LT(errors, variants);      // and harmless ones are accepted
}

TEST(ApplyParameterSet, ReplacesEachPipelinesParametersAndSeeds) {
  std::vector<PipelineSpec> specs = Pipelines();
  ASSERT_TRUE(ApplyParameterSet(TwoSets()[0], &specs).ok());
  ASSERT_EQ(specs[0].params.size(), 2u);
  EXPECT_EQ(specs[0].params[0].section, "amcl");
  EXPECT_EQ(specs[0].params[0].key, "max_particles");
  EXPECT_EQ(specs[0].params[0].value, "1500");
  EXPECT_EQ(specs[0].seed, 7u);
  EXPECT_TRUE(specs[1].params.empty()) << "the set lists no emcl2 values: its defaults, not the project's 900";
  EXPECT_EQ(specs[1].seed, 7u);
  EXPECT_EQ(specs[2].seed, 3u);
  ParameterSet stray;
  stray.name = "stray";
  stray.assignments["gone"] = {"amcl.max_particles=1"};
  specs = Pipelines();
  const Status s = ApplyParameterSet(stray, &specs);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'gone'"), std::string::npos) << s.message();
}

TEST(ApplyParameterSet, FromTheFileBesideTheProjectOrAnErrorNamingTheSetsThereAre) {
  testing::TempDir tmp;
  Project project;
  project.base_dir = tmp.path().string();
  project.pipelines = Pipelines();
  const Status missing = ApplyParameterSetFromFile("fewer particles", *testing::Registry(), &project);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find(kParameterSetsFile), std::string::npos) << missing.message();
  ASSERT_TRUE(WriteParameterSets(tmp.File(kParameterSetsFile), TwoSets()).ok());
  const Status unknown = ApplyParameterSetFromFile("more", *testing::Registry(), &project);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.message().find("'fewer particles', 'Null'"), std::string::npos) << unknown.message();
  ASSERT_TRUE(ApplyParameterSetFromFile("Null", *testing::Registry(), &project).ok());
  ASSERT_EQ(project.pipelines[1].params.size(), 1u);
  EXPECT_EQ(project.pipelines[1].params[0].value, "300");
  EXPECT_EQ(project.pipelines[1].seed, 1u);
}

TEST(ParseAssignment, TheSectionIsTheFirstNameAndTheKeyTheRestDotted) {
  auto nested = ParseAssignment("amcl.lidar_odom.search.linear_window=0.5.1");
  ASSERT_TRUE(nested.ok());
  EXPECT_EQ(nested->section, "amcl");
  EXPECT_EQ(nested->key, "lidar_odom.search.linear_window");
  EXPECT_EQ(nested->value, "0.5.1");
  EXPECT_FALSE(ParseAssignment("max_particles=3").ok());
  EXPECT_FALSE(ParseAssignment("amcl.max_particles").ok());
  EXPECT_FALSE(ParseAssignment(".x=1").ok());
  EXPECT_FALSE(ParseAssignment("amcl.=1").ok());
}

}  // namespace
}  // namespace locstudio
