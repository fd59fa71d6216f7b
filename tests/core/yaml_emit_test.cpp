// The YAML writer's scalars read back as the same strings (yaml_emit.h).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "engine/core/yaml_emit.h"
#include "tests/testing/yaml_values.h"

namespace locstudio {
namespace {

TEST(YamlEmitTest, EveryAwkwardScalarReadsBackAsTheSameString) {
  for (const std::string& value : testing::AwkwardYamlStrings()) {
    const std::string text = YamlScalar(value);
    const YAML::Node node = YAML::Load("key: " + text);
    ASSERT_TRUE(node["key"].IsScalar()) << "'" << value << "' written as " << text;
    EXPECT_EQ(node["key"].Scalar(), value) << "written as " << text;
  }
}

TEST(YamlEmitTest, PlainTextStaysPlainAndAmbiguousTextIsQuoted) {
  EXPECT_EQ(YamlScalar("amcl"), "amcl");
  EXPECT_EQ(YamlScalar("0.05"), "0.05");
  EXPECT_EQ(YamlScalar("Null"), "\"Null\"");
  EXPECT_EQ(YamlScalar(""), "\"\"");
  EXPECT_EQ(YamlScalar("two\nlines"), "\"two\\nlines\"");
}

TEST(YamlEmitTest, DocumentsEndInANewline) {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << "~" << YAML::EndMap;
  EXPECT_EQ(YamlText(out), "name: \"~\"\n");
}

}  // namespace
}  // namespace locstudio
