#pragma once
// Editing a YAML file's text in place, key by key, so that everything else
// in it (comments, blank lines, key order, flow or block style, quoting)
// stays byte for byte. Not a YAML parser: a line-based reader of the subset
// our hand-written files use (block mappings and sequences by indentation,
// one-line flow mappings `{a: 1, b: {c: 2}}`, plain and quoted scalars,
// `#` comments), enough to find a key and the span of its value.
//
//  * Set(path, value): a scalar already there gets the new value in its
//    place (a comment after it keeps its column where the value's length
//    allows); a missing key is inserted at the end of its mapping, at the
//    indentation of its siblings (two more than the parent's when it has
//    none), or before the closing brace of a flow mapping; missing mappings
//    on the way are inserted with it (nested as the surrounding style is).
//  * Remove(path): the key's lines (block) or its entry (flow) go; absent
//    keys are no error.
// A value that would not read back as the same plain string (empty, with
// `#` or `: `, leading indicators, surrounding spaces, words YAML reads as
// booleans or null) is written double-quoted.
//
// What it cannot edit (multi-line flow collections, block scalars in the
// way, a key on a `- ` line removed) is an error, and the text is unchanged.

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

// One step of a path: a mapping key, or (index >= 0) a sequence item.
struct YamlStep {
  std::string key;
  int index = -1;

  static YamlStep Item(int i) { return {"", i}; }
};
using YamlPath = std::vector<YamlStep>;

// "map.file", "pipelines[1].params" (for messages).
std::string YamlPathText(const YamlPath& path);

class YamlTextEditor {
 public:
  explicit YamlTextEditor(std::string text) : text_(std::move(text)) {}

  Status Set(const YamlPath& path, const std::string& value);
  Status Remove(const YamlPath& path);
  // Whether `path` names a node in the text.
  bool Has(const YamlPath& path) const;

  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// `value` as a YAML scalar that reads back as `value`: plain when it can
// be, else double-quoted.
std::string YamlScalarText(std::string_view value);

}  // namespace locstudio
