// In-place YAML edits (yaml_text_edit.h): only the edited key's text
// changes; comments, layout and the other lines stay byte for byte, and
// yaml-cpp reads the result back with the new value.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "engine/core/yaml_text_edit.h"
#include "tests/testing/yaml_values.h"

namespace locstudio {
namespace {

YamlPath Keys(std::initializer_list<const char*> keys) {
  YamlPath path;
  for (const char* k : keys) path.push_back({k});
  return path;
}

std::string Edited(const std::string& text, const YamlPath& path, const std::string& value) {
  YamlTextEditor editor(text);
  const Status s = editor.Set(path, value);
  EXPECT_TRUE(s.ok()) << s.message();
  return editor.text();
}

constexpr char kProject[] =
    "# a comment at the top\n"
    "schema_version: 1\n"
    "name: corridor\n"
    "map:\n"
    "  build: ground_truth     # mapped from the scans\n"
    "  # mask: mask.yaml\n"
    "ground_truth_points:\n"
    "  every: 10\n"
    "\n"
    "pipelines:\n"
    "  - {name: mcl, pipeline: mcl, seed: 1}\n"
    "  - name: amcl   # block style\n"
    "    pipeline: amcl\n"
    "    params:\n"
    "      amcl:\n"
    "        max_particles: 2000   # nav2's\n"
    "report: {title: \"A: b\", map_height: 340}\n";

TEST(YamlTextEdit, AValueIsReplacedInPlaceKeepingItsCommentAndEveryOtherLine) {
  const std::string out = Edited(kProject, Keys({"map", "build"}), "world");
  std::string expected = kProject;
  expected.replace(expected.find("ground_truth     #"), 18, "world            #");
  EXPECT_EQ(out, expected);
  const std::string longer = Edited(kProject, Keys({"map", "build"}), "a_much_longer_value_than_before");
  EXPECT_NE(longer.find("  build: a_much_longer_value_than_before # mapped from the scans\n"), std::string::npos)
      << longer;
}

TEST(YamlTextEdit, AMissingKeyIsInsertedAtTheEndOfItsMappingAtTheSiblingsIndentation) {
  const std::string out = Edited(kProject, Keys({"map", "file_sha256"}), "abc");
  std::string expected = kProject;
  expected.insert(expected.find("  # mask"), "  file_sha256: abc\n");
  EXPECT_EQ(out, expected);
  // Deeper: the missing mappings on the way come with it, nested.
  YamlPath path{{"pipelines"}, YamlStep::Item(1), {"params"}, {"amcl"}, {"lidar_odom.search.linear_window"}};
  const std::string nested = Edited(kProject, path, "0.3");
  EXPECT_NE(nested.find("        max_particles: 2000   # nav2's\n        lidar_odom.search.linear_window: 0.3\n"),
            std::string::npos)
      << nested;
  path = {{"pipelines"}, YamlStep::Item(1), {"params"}, {"emcl2"}, {"num_particles"}};
  const std::string section = Edited(kProject, path, "500");
  EXPECT_NE(section.find("        max_particles: 2000   # nav2's\n      emcl2:\n        num_particles: 500\n"),
            std::string::npos)
      << section;
  const std::string top = Edited("a: 1\nb:\n  c: 2", Keys({"d", "e"}), "3");
  EXPECT_EQ(top, "a: 1\nb:\n  c: 2\nd:\n  e: 3\n");
  const std::string under_empty = Edited("a:\n# note\nb: 1\n", Keys({"a", "x"}), "1");
  EXPECT_EQ(under_empty, "a:\n  x: 1\n# note\nb: 1\n");
}

TEST(YamlTextEdit, FlowMappingsAreEditedInsideTheirBraces) {
  YamlPath path{{"pipelines"}, YamlStep::Item(0), {"seed"}};
  EXPECT_NE(Edited(kProject, path, "7").find("  - {name: mcl, pipeline: mcl, seed: 7}\n"), std::string::npos);
  path = {{"pipelines"}, YamlStep::Item(0), {"params"}, {"mcl"}, {"particles"}};
  EXPECT_NE(
      Edited(kProject, path, "900").find("  - {name: mcl, pipeline: mcl, seed: 1, params: {mcl: {particles: 900}}}\n"),
      std::string::npos);
  EXPECT_EQ(Edited("a: {}\n", Keys({"a", "b"}), "1"), "a: {b: 1}\n");
  EXPECT_EQ(Edited("a: {b: {c: 1}}  # x\n", Keys({"a", "b", "c"}), "22"), "a: {b: {c: 22}}  # x\n");
  EXPECT_EQ(Edited(kProject, Keys({"report", "map_height"}), "500").substr(std::string(kProject).find("report")),
            "report: {title: \"A: b\", map_height: 500}\n");
}

TEST(YamlTextEdit, ValuesWithHashColonOrOtherIndicatorsAreQuotedAndReadBack) {
  EXPECT_EQ(YamlScalarText("map_edited.yaml"), "map_edited.yaml");
  EXPECT_EQ(YamlScalarText("a#b"), "\"a#b\"");
  EXPECT_EQ(YamlScalarText("a: b"), "\"a: b\"");
  for (const std::string& value : testing::AwkwardYamlStrings()) {
    for (const char* text : {"a:\n  b: old   # c\n", "a: {b: old, c: 1}\n", "a: {c: 1}\n"}) {
      const std::string out = Edited(text, Keys({"a", "b"}), value);
      const YAML::Node node = YAML::Load(out);
      ASSERT_TRUE(node["a"]["b"].IsScalar()) << out;
      EXPECT_EQ(node["a"]["b"].Scalar(), value) << out;
      if (std::string(text).find("c:") != std::string::npos && std::string(text).find("{") != std::string::npos) {
        EXPECT_EQ(node["a"]["c"].Scalar(), "1") << out;
      }
    }
  }
}

TEST(YamlTextEdit, RemoveTakesTheKeysLinesOrItsFlowEntryOnly) {
  YamlTextEditor editor(kProject);
  ASSERT_TRUE(editor.Remove(Keys({"map", "build"})).ok());
  std::string expected = kProject;
  expected.erase(expected.find("  build:"), std::string("  build: ground_truth     # mapped from the scans\n").size());
  EXPECT_EQ(editor.text(), expected);
  ASSERT_TRUE(editor.Remove(Keys({"report", "title"})).ok());
  EXPECT_NE(editor.text().find("report: {map_height: 340}\n"), std::string::npos) << editor.text();
  ASSERT_TRUE(editor.Remove(Keys({"report", "map_height"})).ok());
  EXPECT_NE(editor.text().find("report: {}\n"), std::string::npos) << editor.text();
  YamlTextEditor block(kProject);
  ASSERT_TRUE(block.Remove({{"pipelines"}, YamlStep::Item(1), {"params"}}).ok());
  EXPECT_NE(block.text().find("    pipeline: amcl\nreport:"), std::string::npos) << block.text();
  EXPECT_TRUE(block.Remove(Keys({"no", "such"})).ok());
  EXPECT_FALSE(block.Remove({{"pipelines"}, YamlStep::Item(1), {"name"}}).ok()) << "it shares the '- ' line";
}

TEST(YamlTextEdit, WhatItCannotEditIsAnErrorAndTheTextStays) {
  const std::string text = "a: {b: 1,\n  c: 2}\nd: |\n  text\n";
  YamlTextEditor editor(text);
  EXPECT_FALSE(editor.Set(Keys({"a", "b"}), "2").ok());
  EXPECT_EQ(editor.text(), text);
  YamlTextEditor scalar("d: text\n");
  EXPECT_FALSE(scalar.Set(Keys({"d", "e"}), "1").ok()) << "d is a single value";
  EXPECT_EQ(scalar.text(), "d: text\n");
}

}  // namespace
}  // namespace locstudio
