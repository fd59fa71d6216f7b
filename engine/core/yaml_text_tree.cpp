// Reading a YAML text into the nodes YamlTextEditor edits (yaml_text_tree.h).

#include "engine/core/yaml_text_tree.h"

namespace locstudio::yaml_text {

namespace {

struct Logical {
  int line;
  int col;
  bool dash;
};

bool QuoteMayOpen(const std::string& t, std::size_t pos, std::size_t from) {
  if (pos == from) return true;
  const char before = t[pos - 1];
  return before == ' ' || before == '\t' || before == '{' || before == '[' || before == ',' || before == ':';
}

// The end of the quoted scalar opening at `pos` (after its closing quote),
// or kNone when it does not close before `to`.
std::size_t QuotedEnd(const std::string& t, std::size_t pos, std::size_t to) {
  const char q = t[pos];
  for (std::size_t p = pos + 1; p < to; ++p) {
    if (q == '"' && t[p] == '\\') {
      ++p;
    } else if (t[p] == q) {
      if (q == '\'' && p + 1 < to && t[p + 1] == '\'') {
        ++p;
        continue;
      }
      return p + 1;
    }
  }
  return kNone;
}

// Where the comment of [from, to) starts (`to` when none).
std::size_t CommentStart(const std::string& t, std::size_t from, std::size_t to) {
  for (std::size_t p = from; p < to; ++p) {
    if ((t[p] == '"' || t[p] == '\'') && QuoteMayOpen(t, p, from)) {
      const std::size_t end = QuotedEnd(t, p, to);
      if (end == kNone) return to;
      p = end - 1;
    } else if (t[p] == '#' && (p == from || t[p - 1] == ' ' || t[p - 1] == '\t')) {
      return p;
    }
  }
  return to;
}

std::size_t SkipSpaces(const std::string& t, std::size_t p, std::size_t to) {
  while (p < to && (t[p] == ' ' || t[p] == '\t')) ++p;
  return p;
}

std::size_t TrimEnd(const std::string& t, std::size_t from, std::size_t to) {
  while (to > from && (t[to - 1] == ' ' || t[to - 1] == '\t')) --to;
  return to;
}

std::string Unquote(const std::string& raw) {
  if (raw.size() < 2 || (raw.front() != '"' && raw.front() != '\'')) return raw;
  std::string out;
  for (std::size_t i = 1; i + 1 < raw.size(); ++i) {
    if (raw.front() == '"' && raw[i] == '\\' && i + 2 < raw.size()) {
      ++i;
      out += raw[i] == 'n' ? '\n' : raw[i] == 't' ? '\t' : raw[i];
    } else if (raw.front() == '\'' && raw[i] == '\'' && i + 2 < raw.size()) {
      out += '\'';
      ++i;
    } else {
      out += raw[i];
    }
  }
  return out;
}

// The key of "key: ..." in [from, to): its text and the offset of its ':',
// or kNone when the text is no "key:" entry.
std::size_t KeyColon(const std::string& t, std::size_t from, std::size_t to, std::string* key) {
  std::size_t p = from;
  if (p < to && (t[p] == '"' || t[p] == '\'')) {
    const std::size_t end = QuotedEnd(t, p, to);
    if (end == kNone) return kNone;
    *key = Unquote(t.substr(p, end - p));
    p = SkipSpaces(t, end, to);
    return p < to && t[p] == ':' ? p : kNone;
  }
  for (; p < to; ++p) {
    if (t[p] == ':' && (p + 1 == to || t[p + 1] == ' ' || t[p + 1] == '\t' || t[p + 1] == ',' || t[p + 1] == '}')) {
      *key = t.substr(from, TrimEnd(t, from, p) - from);
      return p;
    }
    if (t[p] == ',' || t[p] == '{' || t[p] == '}' || t[p] == '[' || t[p] == ']') return kNone;
  }
  return kNone;
}

// The end of the bracketed collection opening at `pos`, or kNone.
std::size_t BracketEnd(const std::string& t, std::size_t pos, std::size_t to) {
  int depth = 0;
  for (std::size_t p = pos; p < to; ++p) {
    if (t[p] == '"' || t[p] == '\'') {
      p = QuotedEnd(t, p, to);
      if (p == kNone) return kNone;
      --p;
    } else if (t[p] == '{' || t[p] == '[') {
      ++depth;
    } else if ((t[p] == '}' || t[p] == ']') && --depth == 0) {
      return p + 1;
    }
  }
  return kNone;
}

class Reader {
 public:
  explicit Reader(const std::string& t) : t_(t) {
    std::size_t begin = 0;
    while (begin <= t_.size()) {
      std::size_t end = t_.find('\n', begin);
      if (end == kNone) end = t_.size();
      lines_.push_back({begin, end > begin && t_[end - 1] == '\r' ? end - 1 : end});
      if (end == t_.size()) break;
      begin = end + 1;
    }
    for (int l = 0; l < static_cast<int>(lines_.size()); ++l) Split(l);
  }

  Expected<Node> Root() {
    Node root;
    root.col = -2;
    if (logical_.empty()) return root;
    std::size_t i = 0;
    LS_RETURN_IF_ERROR(Block(i, logical_[0].col, &root));
    if (i < logical_.size()) return Error(logical_[i].line, "indentation does not match the lines above");
    return root;
  }

  const std::vector<std::pair<std::size_t, std::size_t>>& lines() const { return lines_; }
  std::size_t LineBegin(int l) const { return lines_[static_cast<std::size_t>(l)].first; }
  std::size_t LineEnd(int l) const { return lines_[static_cast<std::size_t>(l)].second; }

 private:
  static Status Error(int line, const std::string& what) {
    return InvalidArgument("line " + std::to_string(line + 1) + ": " + what);
  }

  // One line as its logical lines: a "- " each, then the content.
  void Split(int l) {
    const auto [begin, end] = lines_[static_cast<std::size_t>(l)];
    std::size_t p = SkipSpaces(t_, begin, end);
    while (p < end && t_[p] == '-' && (p + 1 == end || t_[p + 1] == ' ')) {
      logical_.push_back({l, static_cast<int>(p - begin), true});
      p = SkipSpaces(t_, p + 1, end);
    }
    if (p < end && t_[p] != '#' && CommentStart(t_, p, end) > p)
      logical_.push_back({l, static_cast<int>(p - begin), false});
  }

  std::size_t Offset(const Logical& g) const { return LineBegin(g.line) + static_cast<std::size_t>(g.col); }

  Status Block(std::size_t& i, int indent, Node* owner) {
    owner->child_indent = indent;
    const bool seq = logical_[i].dash;
    owner->kind = seq ? Node::kBlockSeq : Node::kBlockMap;
    while (i < logical_.size() && logical_[i].col == indent && logical_[i].dash == seq) {
      Node child;
      LS_RETURN_IF_ERROR(seq ? Item(i, indent, &child) : Entry(i, indent, &child));
      owner->children.push_back(std::move(child));
    }
    if (i < logical_.size() && logical_[i].col > indent) {
      return Error(logical_[i].line, "indentation does not match the lines above");
    }
    owner->last_line = owner->children.back().last_line;
    return Status::Ok();
  }

  Status Item(std::size_t& i, int indent, Node* item) {
    item->line = logical_[i].line;
    item->last_line = item->line;
    ++i;
    if (i >= logical_.size() || logical_[i].col <= indent) return Status::Ok();  // an empty item
    const Logical& g = logical_[i];
    const std::size_t at = Offset(g), end = LineEnd(g.line);
    std::string key;
    if (!g.dash && t_[at] == '{' && g.line == item->line) {
      LS_RETURN_IF_ERROR(Flow(at, end, g.line, item));
      item->last_line = g.line;
      ++i;
      return Status::Ok();
    }
    if (!g.dash && KeyColon(t_, at, CommentStart(t_, at, end), &key) == kNone) {
      item->kind = Node::kScalar;  // an item that is a plain scalar: not edited
      item->value_begin = at;
      item->value_end = TrimEnd(t_, at, CommentStart(t_, at, end));
      ++i;
      return Status::Ok();
    }
    LS_RETURN_IF_ERROR(Block(i, g.col, item));
    return Status::Ok();
  }

  Status Entry(std::size_t& i, int indent, Node* e) {
    const Logical& g = logical_[i];
    const std::size_t at = Offset(g), end = LineEnd(g.line), comment = CommentStart(t_, at, end);
    e->line = e->last_line = g.line;
    e->col = g.col;
    e->on_dash_line = i > 0 && logical_[i - 1].line == g.line;
    const std::size_t colon = KeyColon(t_, at, comment, &e->key);
    if (colon == kNone) return Error(g.line, "expected 'key: value'");
    ++i;
    const std::size_t rest = SkipSpaces(t_, colon + 1, comment), rest_end = TrimEnd(t_, rest, comment);
    e->comment = comment < end ? comment : kNone;
    if (rest == rest_end) {
      e->value_begin = e->value_end = colon + 1;
      if (i < logical_.size() && (logical_[i].col > indent || (logical_[i].col == indent && logical_[i].dash))) {
        return Block(i, logical_[i].col, e);
      }
      return Status::Ok();
    }
    const char c = t_[rest];
    if (c == '{') {
      LS_RETURN_IF_ERROR(Flow(rest, end, g.line, e));
    } else {
      e->kind = c == '[' || c == '|' || c == '>' || c == '*' || c == '&' || c == '!' ? Node::kOpaque : Node::kScalar;
      e->value_begin = rest;
      e->value_end = rest_end;
      if (c == '[' && BracketEnd(t_, rest, end) == kNone) return Error(g.line, "a multi-line flow list");
    }
    while (i < logical_.size() && logical_[i].col > indent) {  // a block scalar or a multi-line plain one
      e->kind = Node::kOpaque;
      e->last_line = logical_[i++].line;
    }
    return Status::Ok();
  }

  // The flow mapping opening at `pos` (on line `line`, ending by `end`).
  Status Flow(std::size_t pos, std::size_t end, int line, Node* n) {
    if (BracketEnd(t_, pos, end) == kNone) return Error(line, "a multi-line flow mapping");
    n->kind = Node::kFlowMap;
    n->value_begin = pos;
    std::size_t p = SkipSpaces(t_, pos + 1, end);
    while (p < end && t_[p] != '}') {
      Node e;
      e.in_flow = true;
      e.line = e.last_line = line;
      e.entry_begin = p;
      const std::size_t colon = KeyColon(t_, p, end, &e.key);
      if (colon == kNone) return Error(line, "expected 'key: value' in a flow mapping");
      const std::size_t v = SkipSpaces(t_, colon + 1, end);
      if (v < end && t_[v] == '{') {
        LS_RETURN_IF_ERROR(Flow(v, end, line, &e));
      } else if (v < end && (t_[v] == '[' || t_[v] == '"' || t_[v] == '\'')) {
        e.kind = t_[v] == '[' ? Node::kOpaque : Node::kScalar;
        e.value_begin = v;
        e.value_end = t_[v] == '[' ? BracketEnd(t_, v, end) : QuotedEnd(t_, v, end);
      } else {
        std::size_t q = v;
        while (q < end && t_[q] != ',' && t_[q] != '}') ++q;
        e.value_begin = v;
        e.value_end = TrimEnd(t_, v, q);
        e.kind = e.value_end > v ? Node::kScalar : Node::kNull;
        if (e.kind == Node::kNull) e.value_begin = e.value_end = colon + 1;
      }
      e.entry_end = std::max(e.value_end, colon + 1);
      n->children.push_back(std::move(e));
      p = SkipSpaces(t_, n->children.back().entry_end, end);
      if (p < end && t_[p] == ',') p = SkipSpaces(t_, p + 1, end);
    }
    n->value_end = p + 1;
    return Status::Ok();
  }

  const std::string& t_;
  std::vector<std::pair<std::size_t, std::size_t>> lines_;  // [begin, end) of each line, without its newline
  std::vector<Logical> logical_;
};

}  // namespace

Expected<Tree> ReadTree(const std::string& text) {
  Reader reader(text);
  Tree tree;
  LS_ASSIGN_OR_RETURN(tree.root, reader.Root());
  tree.lines = reader.lines();
  return tree;
}

const Node* Child(const Node& n, const YamlStep& step) {
  if (step.index >= 0) {
    if (n.kind != Node::kBlockSeq || step.index >= static_cast<int>(n.children.size())) return nullptr;
    return &n.children[static_cast<std::size_t>(step.index)];
  }
  if (n.kind != Node::kBlockMap && n.kind != Node::kFlowMap) return nullptr;
  for (const Node& c : n.children) {
    if (c.key == step.key) return &c;
  }
  return nullptr;
}

}  // namespace locstudio::yaml_text
