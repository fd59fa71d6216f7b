// Line-based in-place edits of YAML text (see yaml_text_edit.h).

#include "engine/core/yaml_text_edit.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "engine/core/yaml_text_tree.h"

namespace locstudio {

namespace {

using yaml_text::kNone;
using yaml_text::Node;

// The nodes along `path` from the root (as far as they exist).
std::vector<const Node*> Walk(const Node& root, const YamlPath& path) {
  std::vector<const Node*> out{&root};
  for (const YamlStep& step : path) {
    const Node* next = yaml_text::Child(*out.back(), step);
    if (next == nullptr) break;
    out.push_back(next);
  }
  return out;
}

// `steps` (keys) holding `value`, as flow text: "a: {b: value}".
std::string FlowText(const YamlPath& steps, std::size_t from, const std::string& value) {
  std::string out = YamlScalarText(steps[from].key) + ": ";
  if (from + 1 == steps.size()) return out + value;
  return out + "{" + FlowText(steps, from + 1, value) + "}";
}

// The same as block lines at `indent`, two more per level.
std::string BlockText(const YamlPath& steps, std::size_t from, int indent, const std::string& value) {
  std::string out;
  for (std::size_t k = from; k < steps.size(); ++k) {
    out += std::string(static_cast<std::size_t>(indent + 2 * static_cast<int>(k - from)), ' ') +
           YamlScalarText(steps[k].key) + ":" + (k + 1 == steps.size() ? " " + value : "") + "\n";
  }
  return out;
}

bool NeedsQuotes(std::string_view v) {
  if (v.empty() || v.front() == ' ' || v.back() == ' ' || v.back() == ':') return true;
  static const std::string_view kIndicators = "?:,[]{}#&*!|>'\"%@`";
  if (kIndicators.find(v.front()) != std::string_view::npos) return true;
  if (v.front() == '-' && (v.size() == 1 || v[1] == ' ')) return true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(v[i]);
    if (c < 0x20 || c == 0x7f || v[i] == '#' || v[i] == ',' || v[i] == '[' || v[i] == ']' || v[i] == '{' ||
        v[i] == '}') {
      return true;
    }
    if (v[i] == ':' && i + 1 < v.size() && v[i + 1] == ' ') return true;
  }
  std::string lower(v);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower == "~" || lower == "null";
}

}  // namespace

std::string YamlScalarText(std::string_view value) {
  if (!NeedsQuotes(value)) return std::string(value);
  std::string out = "\"";
  for (const char ch : value) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string YamlPathText(const YamlPath& path) {
  std::string out;
  for (const YamlStep& s : path) {
    if (s.index >= 0)
      out += "[" + std::to_string(s.index) + "]";
    else
      out += (out.empty() ? "" : ".") + s.key;
  }
  return out;
}

bool YamlTextEditor::Has(const YamlPath& path) const {
  auto tree = yaml_text::ReadTree(text_);
  return tree.ok() && Walk(tree->root, path).size() == path.size() + 1;
}

Status YamlTextEditor::Set(const YamlPath& path, const std::string& value) {
  LS_ASSIGN_OR_RETURN(const yaml_text::Tree tree, yaml_text::ReadTree(text_));
  const Node& root = tree.root;
  const std::vector<const Node*> found = Walk(root, path);
  const Node& last = *found.back();
  const std::string where = YamlPathText(path);
  const std::string scalar = YamlScalarText(value);
  if (found.size() == path.size() + 1) {  // there: the value in its place
    if (last.kind == Node::kScalar) {
      if (last.comment == kNone) {
        text_.replace(last.value_begin, last.value_end - last.value_begin, scalar);
        return Status::Ok();
      }
      // Keep the comment's column where the new length allows.
      const long gap = static_cast<long>(last.comment - last.value_end) +
                       static_cast<long>(last.value_end - last.value_begin) - static_cast<long>(scalar.size());
      text_.replace(last.value_begin, last.comment - last.value_begin,
                    scalar + std::string(static_cast<std::size_t>(std::max(1L, gap)), ' '));
      return Status::Ok();
    }
    if (last.kind == Node::kNull) {
      text_.insert(last.value_begin, " " + scalar);
      return Status::Ok();
    }
    return InvalidArgument(where + ": not a single value; not edited in place");
  }
  const std::size_t from = found.size() - 1;  // path[from] is the first step missing
  for (std::size_t k = from; k < path.size(); ++k) {
    if (path[k].index >= 0) return InvalidArgument(where + ": a list item to add; not edited in place");
  }
  if (last.kind == Node::kFlowMap) {
    const std::string entry = FlowText(path, from, scalar);
    if (last.children.empty())
      text_.insert(last.value_begin + 1, entry);
    else
      text_.insert(last.children.back().entry_end, ", " + entry);
    return Status::Ok();
  }
  if (last.kind == Node::kNull && last.in_flow) {
    text_.insert(last.value_begin, " {" + FlowText(path, from, scalar) + "}");
    return Status::Ok();
  }
  if (last.kind != Node::kBlockMap && last.kind != Node::kNull) {
    return InvalidArgument(where + ": " + YamlPathText(YamlPath(path.begin(), path.begin() + static_cast<long>(from))) +
                           " is not a mapping; not edited in place");
  }
  // Block: after the mapping's last line, at its children's indentation.
  const bool empty = last.kind == Node::kNull;
  const int indent = empty ? std::max(0, last.col + 2) : last.child_indent;
  const int after = empty ? last.line : last.last_line;
  std::size_t at = after < 0 ? text_.size() : tree.LineEnd(after);
  std::string block = BlockText(path, from, indent, scalar);
  if (at < text_.size() && text_[at] == '\r') ++at;
  if (at < text_.size()) {
    ++at;  // after the newline
  } else if (!text_.empty() && text_.back() != '\n') {
    block = "\n" + block;
  }
  text_.insert(at, block);
  return Status::Ok();
}

Status YamlTextEditor::Remove(const YamlPath& path) {
  LS_ASSIGN_OR_RETURN(const yaml_text::Tree tree, yaml_text::ReadTree(text_));
  const Node& root = tree.root;
  const std::vector<const Node*> found = Walk(root, path);
  if (found.size() != path.size() + 1 || path.empty()) return Status::Ok();
  const Node& node = *found.back();
  const Node& parent = *found[found.size() - 2];
  if (node.in_flow) {
    const auto& siblings = parent.children;
    const std::size_t k = static_cast<std::size_t>(&node - siblings.data());
    if (k > 0)
      text_.erase(siblings[k - 1].entry_end, node.entry_end - siblings[k - 1].entry_end);
    else if (siblings.size() > 1)
      text_.erase(node.entry_begin, siblings[1].entry_begin - node.entry_begin);
    else
      text_.erase(node.entry_begin, node.entry_end - node.entry_begin);
    return Status::Ok();
  }
  if (node.on_dash_line || path.back().index >= 0) {
    return InvalidArgument(YamlPathText(path) + ": shares its line with '- '; not removed in place");
  }
  const std::size_t begin = tree.LineBegin(node.line);
  std::size_t end = tree.LineEnd(node.last_line);
  while (end < text_.size() && text_[end] != '\n') ++end;
  text_.erase(begin, std::min(text_.size(), end + 1) - begin);
  return Status::Ok();
}

}  // namespace locstudio
