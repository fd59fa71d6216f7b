#pragma once
// Strings that a hand-written YAML writer gets wrong: each reads back as
// something else (null, a bool, a number, a mapping, a comment, trimmed or
// folded text) unless the writer quotes or escapes it. Every YAML writer's
// round-trip test feeds these through its reader.

#include <string>
#include <vector>

namespace locstudio::testing {

inline const std::vector<std::string>& AwkwardYamlStrings() {
  static const std::vector<std::string> kValues = {
      "Null",
      "~",
      "null",
      "true",
      "123",
      "1e3",
      "a: b",
      "#x",
      "x #y",
      "- item",
      "[1, 2]",
      "{a: 1}",
      "'single'",
      "\"double\"",
      "  leading spaces",
      "trailing spaces  ",
      "two\nlines",
      "tab\there",
      "back\\slash",
      "ünïcødé — 東京 €",
      "",
  };
  return kValues;
}

}  // namespace locstudio::testing
