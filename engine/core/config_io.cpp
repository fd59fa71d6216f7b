#include "engine/core/config_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "engine/core/file_util.h"
#include "engine/core/yaml_keys.h"

namespace locstudio {

namespace {

ConfigView* FindView(std::vector<ConfigView>& views, std::string_view section) {
  for (auto& v : views) {
    if (v.section() == section) return &v;
  }
  return nullptr;
}

std::string QuoteIfNeeded(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/')) plain = false;
  }
  if (s == "true" || s == "false" || s == "null" || s == "yes" || s == "no" || s == "on" || s == "off") plain = false;
  if (plain) {
    double d;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
    if (ec == std::errc() && end == s.data() + s.size()) plain = false;  // would read back as a number
  }
  if (plain) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string RangeComment(const FieldInfo& info) {
  auto num = [](double v) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
    return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
  };
  switch (info.type) {
    case FieldType::kDouble:
    case FieldType::kInt: {
      std::string lo = std::isinf(info.min) ? "-inf" : num(info.min);
      std::string hi = std::isinf(info.max) ? "inf" : num(info.max);
      return "[" + lo + ", " + hi + "]" + (info.unit.empty() ? "" : " " + info.unit);
    }
    case FieldType::kBool: return "true|false";
    case FieldType::kChoice:
    case FieldType::kEnum: {
      std::string c;
      for (const auto& s : info.choices) c += (c.empty() ? "" : "|") + s;
      return c;
    }
    case FieldType::kString: return "text";
  }
  return "";
}

// Writes `fields` (all keys start with `prefix`) at `depth`: a plain key as
// key: value, the fields of a group (the next dotted part) as one nested
// mapping where the group first appears.
void EmitFields(const ConfigView& view, const std::vector<const BoundField*>& fields, const std::string& prefix,
                int depth, bool with_comments, std::string* out) {
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  std::vector<std::string> groups_done;
  for (const BoundField* f : fields) {
    const std::string rest = f->info->key.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot == std::string::npos) {
      if (with_comments) *out += indent + "# " + f->info->description + " (" + RangeComment(*f->info) + ")\n";
      std::string value = view.GetText(*f);
      if (f->info->type == FieldType::kString || f->info->has_choices()) value = QuoteIfNeeded(value);
      *out += indent + rest + ": " + value + "\n";
      continue;
    }
    const std::string group = rest.substr(0, dot);
    if (std::find(groups_done.begin(), groups_done.end(), group) != groups_done.end()) continue;
    groups_done.push_back(group);
    const std::string group_prefix = prefix + group + ".";
    std::vector<const BoundField*> members;
    for (const BoundField* g : fields) {
      if (g->info->key.compare(0, group_prefix.size(), group_prefix) == 0) members.push_back(g);
    }
    *out += indent + group + ":\n";
    EmitFields(view, members, group_prefix, depth + 1, with_comments, out);
  }
}

// The keys of one section; a mapping under a key is the group of that
// key's nested fields (amcl: {lidar_odom: {search: {linear_window: 0.3}}}),
// and a dotted key names a nested field directly (lidar_odom.search.x: 1).
// Keys repeated in either spelling are errors.
Status LoadSection(const YAML::Node& section, const std::string& source, ConfigView& view) {
  return ForEachYamlLeaf(section, source, view.section(),
                         [&](const YAML::Node& key_node, const std::string& key, const YAML::Node& value) -> Status {
                           if (!value.IsScalar()) {
                             return ParseError(source, YamlLine(value),
                                               view.section() + "." + key + ": expected a single value");
                           }
                           Status s = view.SetFromText(key, value.Scalar());
                           if (!s.ok()) return ParseError(source, YamlLine(key_node), s.message());
                           return Status::Ok();
                         });
}

}  // namespace

Status LoadConfigYamlText(std::string_view yaml_text, const std::string& source, std::vector<ConfigView>& views,
                          bool allow_unknown_sections) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    return ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  if (root.IsNull()) return Status::Ok();  // empty file: all defaults
  if (!root.IsMap()) return ParseError(source, YamlLine(root), "expected a mapping of sections at the top level");
  return ForEachYamlKey(
      root, source, "", [&](const YAML::Node& key_node, const std::string& name, const YAML::Node& section) -> Status {
        ConfigView* view = FindView(views, name);
        if (view == nullptr) {
          if (allow_unknown_sections) return Status::Ok();
          std::string known;
          for (const auto& v : views) known += (known.empty() ? "" : ", ") + v.section();
          return ParseError(source, YamlLine(key_node),
                            "unknown section '" + name + "' (expected one of: " + known + ")");
        }
        if (section.IsNull()) return Status::Ok();
        if (!section.IsMap()) {
          return ParseError(source, YamlLine(section), "section '" + name + "' must be a mapping of key: value");
        }
        return LoadSection(section, source, *view);
      });
}

Status LoadConfigYamlFile(const std::string& path, std::vector<ConfigView>& views, bool allow_unknown_sections) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path, kMaxConfigFileBytes));
  return LoadConfigYamlText(text, path, views, allow_unknown_sections);
}

Status ApplyOverride(std::string_view assignment, std::vector<ConfigView>& views) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    return InvalidArgument("override '" + std::string(assignment) + "': expected section.key=value");
  }
  const std::string_view lhs = assignment.substr(0, eq);
  const std::string_view value = assignment.substr(eq + 1);
  // section.key, where the key may itself be dotted (amcl.lidar_odom.search.linear_window).
  ConfigView* section = nullptr;
  for (auto& v : views) {
    const std::string& name = v.section();
    if (lhs.size() > name.size() && lhs[name.size()] == '.' && lhs.substr(0, name.size()) == name &&
        (section == nullptr || name.size() > section->section().size())) {
      section = &v;
    }
  }
  if (section != nullptr) return section->SetFromText(lhs.substr(section->section().size() + 1), value);
  // A key without its section, when only one view has it.
  ConfigView* owner = nullptr;
  for (auto& v : views) {
    if (v.Find(lhs) != nullptr) {
      if (owner != nullptr) {
        return InvalidArgument("override '" + std::string(assignment) + "': '" + std::string(lhs) +
                               "' exists in sections " + owner->section() + " and " + v.section() +
                               "; write section.key=value");
      }
      owner = &v;
    }
  }
  if (owner != nullptr) return owner->SetFromText(lhs, value);
  const auto dot = lhs.find('.');
  if (dot != std::string_view::npos) {
    std::string known;
    for (const auto& v : views) known += (known.empty() ? "" : ", ") + v.section();
    return InvalidArgument("override '" + std::string(assignment) + "': unknown section '" +
                           std::string(lhs.substr(0, dot)) + "' (known: " + known + ")");
  }
  return InvalidArgument("override '" + std::string(assignment) + "': unknown parameter");
}

std::string ConfigToYaml(const std::vector<ConfigView>& views, bool with_comments) {
  std::string out;
  for (const auto& view : views) {
    out += view.section() + ":\n";
    std::vector<const BoundField*> fields;
    for (const auto& f : view.fields()) fields.push_back(&f);
    EmitFields(view, fields, "", 1, with_comments, &out);
  }
  return out;
}

Status SaveConfigYamlFile(const std::string& path, const std::vector<ConfigView>& views, bool with_comments) {
  return WriteFileAtomic(path, ConfigToYaml(views, with_comments));
}

}  // namespace locstudio
