#pragma once
// The nodes of a YAML text as YamlTextEditor sees them (the subset in
// yaml_text_edit.h), each with where it is in the text: an internal part
// of the editor, in its own file so each stays short.

#include <string>
#include <utility>
#include <vector>

#include "engine/core/status.h"
#include "engine/core/yaml_text_edit.h"

namespace locstudio::yaml_text {

inline constexpr std::size_t kNone = std::string::npos;

// A key or item and its value, with where they are in the text.
struct Node {
  enum Kind { kNull, kScalar, kBlockMap, kBlockSeq, kFlowMap, kOpaque } kind = kNull;
  std::string key;
  int line = -1;                // the line of the key or dash (block)
  int col = 0;                  // the key's column (block)
  bool on_dash_line = false;    // a block key sharing its line with '- '
  bool in_flow = false;         // an entry of a flow mapping
  std::size_t entry_begin = 0;  // flow entry: from its key ...
  std::size_t entry_end = 0;    // ... to the end of its value
  std::size_t value_begin = 0;  // scalar: its span; null: just after ':'; flow mapping: '{' ...
  std::size_t value_end = 0;    // ... and after '}'
  std::size_t comment = kNone;  // block line: where the comment after the value starts
  int child_indent = -1;        // block mapping or sequence: the children's column
  int last_line = -1;           // the last line of the node's content
  std::vector<Node> children;
};

struct Tree {
  Node root;
  std::vector<std::pair<std::size_t, std::size_t>> lines;  // [begin, end) of each line, without its newline

  std::size_t LineBegin(int l) const { return lines[static_cast<std::size_t>(l)].first; }
  std::size_t LineEnd(int l) const { return lines[static_cast<std::size_t>(l)].second; }
};

// The tree of `text`; an error names the line it cannot read.
Expected<Tree> ReadTree(const std::string& text);

// The child of `n` at `step`, or null.
const Node* Child(const Node& n, const YamlStep& step);

}  // namespace locstudio::yaml_text
