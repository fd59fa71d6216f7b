#include "engine/core/config.h"

#include <gtest/gtest.h>

#include "engine/core/config_io.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct FilterConfig {
  int particles = 500;
  double sigma_hit_m = 0.2;
  bool use_beam_model = false;
  std::string model = "likelihood_field";
  std::string label = "run";

  static const FieldTable<FilterConfig>& Fields() {
    static const auto table = FieldTable<FilterConfig>()
                                  .Int("particles", &FilterConfig::particles, "", 1, 100000, "particle count")
                                  .Double("sigma_hit", &FilterConfig::sigma_hit_m, "m", 0.001, 5.0, "hit noise")
                                  .Bool("use_beam_model", &FilterConfig::use_beam_model, "beam model instead")
                                  .Choice("model", &FilterConfig::model, {"likelihood_field", "beam"}, "model")
                                  .String("label", &FilterConfig::label, "free text");
    return table;
  }
  Status Validate() const {
    if (use_beam_model && model != "beam") return InvalidArgument("model: must be beam when use_beam_model");
    return Status::Ok();
  }
};

struct OtherConfig {
  double particles = 1.0;  // same key in another section
  static const FieldTable<OtherConfig>& Fields() {
    static const auto table = FieldTable<OtherConfig>().Double("particles", &OtherConfig::particles, "", 0, 10, "x");
    return table;
  }
  Status Validate() const { return Status::Ok(); }
};

TEST(ConfigTest, YamlLoadSetsKnownKeysAndKeepsOthers) {
  FilterConfig c;
  std::vector<ConfigView> views{Bind("filter", c)};
  ASSERT_TRUE(LoadConfigYamlText("filter:\n  particles: 2000\n  model: beam\n", "f.yaml", views).ok());
  EXPECT_EQ(c.particles, 2000);
  EXPECT_EQ(c.model, "beam");
  EXPECT_DOUBLE_EQ(c.sigma_hit_m, 0.2);
}

TEST(ConfigTest, UnknownKeyIsAnErrorNamingKeyFileAndLine) {
  FilterConfig c;
  std::vector<ConfigView> views{Bind("filter", c)};
  const Status s = LoadConfigYamlText("filter:\n  particles: 10\n  partciles: 20\n", "params.yaml", views);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("params.yaml:3"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("filter.partciles"), std::string::npos) << s.message();
  const Status sec = LoadConfigYamlText("filtr:\n  particles: 10\n", "params.yaml", views);
  EXPECT_NE(sec.message().find("unknown section 'filtr'"), std::string::npos) << sec.message();
  EXPECT_TRUE(LoadConfigYamlText("other: {a: 1}\n", "p.yaml", views, /*allow_unknown_sections=*/true).ok());
}

TEST(ConfigTest, TypeAndRangeErrorsLeaveTheValueUnchanged) {
  FilterConfig c;
  ConfigView v = Bind("filter", c);
  EXPECT_FALSE(v.SetFromText("particles", "lots").ok());
  EXPECT_FALSE(v.SetFromText("particles", "0").ok());
  EXPECT_FALSE(v.SetFromText("particles", "2.5").ok());
  EXPECT_FALSE(v.SetFromText("sigma_hit", "nan").ok());
  EXPECT_FALSE(v.SetFromText("use_beam_model", "maybe").ok());
  const Status choice = v.SetFromText("model", "sonar");
  EXPECT_NE(choice.message().find("likelihood_field, beam"), std::string::npos);
  EXPECT_EQ(c.particles, 500);
  EXPECT_EQ(c.model, "likelihood_field");
  const Status range = v.SetFromText("sigma_hit", "9");
  EXPECT_NE(range.message().find("filter.sigma_hit = 9 is outside its range [0.001, 5] m"), std::string::npos)
      << range.message();
}

TEST(ConfigTest, OverridesResolveSectionsAndAmbiguity) {
  FilterConfig f;
  OtherConfig o;
  std::vector<ConfigView> views{Bind("filter", f), Bind("other", o)};
  ASSERT_TRUE(ApplyOverride("filter.particles=3000", views).ok());
  EXPECT_EQ(f.particles, 3000);
  ASSERT_TRUE(ApplyOverride("sigma_hit=0.5", views).ok());
  EXPECT_DOUBLE_EQ(f.sigma_hit_m, 0.5);
  EXPECT_NE(ApplyOverride("particles=3", views).message().find("exists in sections filter and other"),
            std::string::npos);
  EXPECT_FALSE(ApplyOverride("nokey", views).ok());
  EXPECT_FALSE(ApplyOverride("filter.nope=1", views).ok());
}

TEST(ConfigTest, SavedYamlLoadsBackToTheSameValues) {
  FilterConfig c;
  c.particles = 1234;
  c.sigma_hit_m = 0.1 + 0.2;  // not exactly representable in short decimal
  c.label = "two words: yes";
  c.use_beam_model = true;
  std::vector<ConfigView> views{Bind("filter", c)};
  testing::TempDir dir;
  ASSERT_TRUE(SaveConfigYamlFile(dir.File("c.yaml"), views, /*with_comments=*/true).ok());
  FilterConfig d;
  std::vector<ConfigView> dviews{Bind("filter", d)};
  ASSERT_TRUE(LoadConfigYamlFile(dir.File("c.yaml"), dviews).ok());
  EXPECT_EQ(d.particles, 1234);
  EXPECT_EQ(d.sigma_hit_m, c.sigma_hit_m);
  EXPECT_EQ(d.label, c.label);
  EXPECT_TRUE(d.use_beam_model);
  const std::string yaml = ConfigToYaml(views, true);
  EXPECT_NE(yaml.find("# hit noise ([0.001, 5] m)"), std::string::npos) << yaml;
}

TEST(ConfigTest, ValidateReportsRangeThenCrossFieldProblems) {
  FilterConfig c;
  EXPECT_TRUE(ValidateConfig(c, "filter").ok());
  c.use_beam_model = true;
  EXPECT_NE(ValidateConfig(c, "filter").message().find("filter.model"), std::string::npos);
  c.use_beam_model = false;
  c.particles = -3;
  EXPECT_NE(ValidateConfig(c, "filter").message().find("filter.particles"), std::string::npos);
}

TEST(ConfigTest, MalformedYamlNamesTheLine) {
  FilterConfig c;
  std::vector<ConfigView> views{Bind("filter", c)};
  const Status s = LoadConfigYamlText("filter:\n  particles: [1, 2\n", "bad.yaml", views);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bad.yaml:"), std::string::npos) << s.message();
  EXPECT_FALSE(LoadConfigYamlText("filter:\n  particles: [1, 2]\n", "bad.yaml", views).ok());
  EXPECT_FALSE(LoadConfigYamlText("- a\n- b\n", "bad.yaml", views).ok());
}

}  // namespace
}  // namespace locstudio
