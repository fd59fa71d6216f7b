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

enum class Shape { kRound, kSquare, kRagged };

// A config that embeds another (as a filter embeds its LiDAR odometry):
// the window's fields under "window.", the shape as an enum.
struct WindowConfig {
  double linear_m = 0.2;
  Shape shape = Shape::kRound;
  static const FieldTable<WindowConfig>& Fields() {
    static const auto table =
        FieldTable<WindowConfig>()
            .Double("linear", &WindowConfig::linear_m, "m", 0, 5, "search +-")
            .Enum("shape", &WindowConfig::shape,
                  {{"round", Shape::kRound}, {"square", Shape::kSquare}, {"ragged", Shape::kRagged}}, "outline");
    return table;
  }
  Status Validate() const {
    if (shape == Shape::kRagged && linear_m > 1.0) return InvalidArgument("shape: ragged needs linear <= 1");
    return Status::Ok();
  }
};

struct MatcherConfig {
  int points = 20;
  WindowConfig window;
  static const FieldTable<MatcherConfig>& Fields() {
    static const auto table = FieldTable<MatcherConfig>()
                                  .Int("points", &MatcherConfig::points, "", 1, 1000, "fewest points")
                                  .Nested("window", &MatcherConfig::window);
    return table;
  }
  Status Validate() const { return Status::Ok(); }
};

struct TrackerConfig {
  Shape marker = Shape::kSquare;
  MatcherConfig matcher;
  MatcherConfig backup;
  static const FieldTable<TrackerConfig>& Fields() {
    static const auto table =
        FieldTable<TrackerConfig>()
            .Enum("marker", &TrackerConfig::marker, {{"round", Shape::kRound}, {"square", Shape::kSquare}}, "marker")
            .Nested("matcher", &TrackerConfig::matcher)
            .Nested("backup", &TrackerConfig::backup);
    return table;
  }
  Status Validate() const { return Status::Ok(); }
};

TEST(ConfigTest, EnumFieldsReadAndWriteTheirNames) {
  TrackerConfig c;
  ConfigView v = Bind("tracker", c);
  const BoundField* marker = v.Find("marker");
  ASSERT_NE(marker, nullptr);
  EXPECT_EQ(marker->info->type, FieldType::kEnum);
  EXPECT_TRUE(marker->info->has_choices());
  EXPECT_EQ(marker->info->choices, (std::vector<std::string>{"round", "square"}));
  EXPECT_EQ(v.GetText(*marker), "square");
  ASSERT_TRUE(v.SetFromText("marker", "round").ok());
  EXPECT_EQ(c.marker, Shape::kRound);
  // A value the table does not name (ragged is a Shape, but not a marker)
  // is refused, with the names that are allowed.
  const Status bad = v.SetFromText("marker", "ragged");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("tracker.marker: expected one of round, square, got 'ragged'"), std::string::npos)
      << bad.message();
  EXPECT_EQ(c.marker, Shape::kRound);
  c.marker = Shape::kRagged;  // set in code to a value without a name
  EXPECT_FALSE(ValidateConfig(c, "tracker").ok());
  c.marker = Shape::kSquare;
  EXPECT_TRUE(ValidateConfig(c, "tracker").ok());
}

TEST(ConfigTest, NestedConfigsHaveDottedKeysEverywhere) {
  TrackerConfig c;
  std::vector<ConfigView> views{Bind("tracker", c)};
  ASSERT_NE(views[0].Find("matcher.window.linear"), nullptr);
  ASSERT_NE(views[0].Find("backup.window.shape"), nullptr);
  EXPECT_TRUE(views[0].HasGroup("matcher.window"));
  EXPECT_FALSE(views[0].HasGroup("matcher.win"));
  // Overrides: section.group.key, and the key alone when one view has it.
  ASSERT_TRUE(ApplyOverride("tracker.matcher.window.linear=0.7", views).ok());
  EXPECT_DOUBLE_EQ(c.matcher.window.linear_m, 0.7);
  EXPECT_DOUBLE_EQ(c.backup.window.linear_m, 0.2);  // two embeddings, two instances
  ASSERT_TRUE(ApplyOverride("backup.window.shape=square", views).ok());
  EXPECT_EQ(c.backup.window.shape, Shape::kSquare);
  const Status typo = ApplyOverride("tracker.matcher.window.linaer=1", views);
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.message().find("matcher.window.{linear, shape}"), std::string::npos) << typo.message();
  // YAML: nested mappings, or dotted keys.
  ASSERT_TRUE(LoadConfigYamlText("tracker:\n  matcher:\n    points: 7\n    window: {linear: 0.4, shape: ragged}\n"
                                 "  backup.window.linear: 0.9\n",
                                 "t.yaml", views)
                  .ok());
  EXPECT_EQ(c.matcher.points, 7);
  EXPECT_DOUBLE_EQ(c.matcher.window.linear_m, 0.4);
  EXPECT_EQ(c.matcher.window.shape, Shape::kRagged);
  EXPECT_DOUBLE_EQ(c.backup.window.linear_m, 0.9);
  const Status unknown = LoadConfigYamlText("tracker:\n  matcher:\n    window:\n      size: 1\n", "t.yaml", views);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.message().find("t.yaml:4"), std::string::npos) << unknown.message();
  EXPECT_NE(unknown.message().find("tracker.matcher.window.size"), std::string::npos) << unknown.message();
  // The embedded struct's Validate() runs, and names the field by its full key.
  c.matcher.window.linear_m = 2.0;
  const Status invalid = ValidateConfig(c, "tracker");
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.message().find("tracker.matcher.window.shape: ragged needs"), std::string::npos)
      << invalid.message();
}

TEST(ConfigTest, NestedConfigsWriteNestedYamlThatReadsBack) {
  TrackerConfig c;
  c.matcher.window.linear_m = 0.1 + 0.2;
  c.backup.points = 3;
  c.backup.window.shape = Shape::kRagged;
  std::vector<ConfigView> views{Bind("tracker", c)};
  const std::string yaml = ConfigToYaml(views, /*with_comments=*/true);
  EXPECT_NE(yaml.find("tracker:\n  # marker (round|square)\n  marker: square\n  matcher:\n    # fewest points"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("\n    window:\n      # search +- ([0, 5] m)\n      linear: 0.30000000000000004\n"),
            std::string::npos)
      << yaml;
  TrackerConfig d;
  std::vector<ConfigView> dviews{Bind("tracker", d)};
  ASSERT_TRUE(LoadConfigYamlText(yaml, "defaults.yaml", dviews).ok());
  EXPECT_EQ(d.matcher.window.linear_m, c.matcher.window.linear_m);
  EXPECT_EQ(d.backup.points, 3);
  EXPECT_EQ(d.backup.window.shape, Shape::kRagged);
}

TEST(ConfigTest, DuplicateKeysAreErrorsNamingFileAndLine) {
  FilterConfig f;
  std::vector<ConfigView> views{Bind("filter", f)};
  const Status key =
      LoadConfigYamlText("filter:\n  particles: 10\n  sigma_hit: 0.1\n  particles: 20\n", "params.yaml", views);
  ASSERT_FALSE(key.ok());
  EXPECT_NE(key.message().find("params.yaml:4: duplicate key 'filter.particles'"), std::string::npos) << key.message();
  const Status section = LoadConfigYamlText("filter:\n  particles: 10\nfilter:\n  label: x\n", "params.yaml", views);
  ASSERT_FALSE(section.ok());
  EXPECT_NE(section.message().find("params.yaml:3: duplicate key"), std::string::npos) << section.message();
  // A skipped section repeated is still a malformed file.
  EXPECT_FALSE(LoadConfigYamlText("other: {a: 1}\nother: {a: 2}\n", "p.yaml", views, true).ok());
  // The same nested field written both ways.
  TrackerConfig t;
  std::vector<ConfigView> tviews{Bind("tracker", t)};
  const Status both = LoadConfigYamlText(
      "tracker:\n  matcher.window.linear: 0.1\n  matcher:\n    window: {linear: 0.2}\n", "t.yaml", tviews);
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.message().find("t.yaml:4: duplicate key 'tracker.matcher.window.linear'"), std::string::npos)
      << both.message();
}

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
