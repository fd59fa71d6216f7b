#include "engine/core/config_io.h"

#include <yaml-cpp/yaml.h>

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
    case FieldType::kChoice: {
      std::string c;
      for (const auto& s : info.choices) c += (c.empty() ? "" : "|") + s;
      return c;
    }
    case FieldType::kString: return "text";
  }
  return "";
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
  for (const auto& section : root) {
    if (!section.first.IsScalar()) return ParseError(source, YamlLine(section.first), "expected a section name");
    const std::string name = section.first.Scalar();
    ConfigView* view = FindView(views, name);
    if (view == nullptr) {
      if (allow_unknown_sections) continue;
      std::string known;
      for (const auto& v : views) known += (known.empty() ? "" : ", ") + v.section();
      return ParseError(source, YamlLine(section.first), "unknown section '" + name + "' (expected one of: " + known + ")");
    }
    if (section.second.IsNull()) continue;
    if (!section.second.IsMap()) {
      return ParseError(source, YamlLine(section.second), "section '" + name + "' must be a mapping of key: value");
    }
    for (const auto& kv : section.second) {
      const long line = YamlLine(kv.first);
      if (!kv.first.IsScalar()) return ParseError(source, line, "expected a parameter name in section '" + name + "'");
      const std::string key = kv.first.Scalar();
      if (!kv.second.IsScalar()) {
        return ParseError(source, YamlLine(kv.second), name + "." + key + ": expected a single value");
      }
      Status s = view->SetFromText(key, kv.second.Scalar());
      if (!s.ok()) return ParseError(source, line, s.message());
    }
  }
  return Status::Ok();
}

Status LoadConfigYamlFile(const std::string& path, std::vector<ConfigView>& views, bool allow_unknown_sections) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return LoadConfigYamlText(text, path, views, allow_unknown_sections);
}

Status ApplyOverride(std::string_view assignment, std::vector<ConfigView>& views) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    return InvalidArgument("override '" + std::string(assignment) + "': expected section.key=value");
  }
  const std::string_view lhs = assignment.substr(0, eq);
  const std::string_view value = assignment.substr(eq + 1);
  const auto dot = lhs.rfind('.');
  if (dot != std::string_view::npos) {
    ConfigView* view = FindView(views, lhs.substr(0, dot));
    if (view == nullptr) {
      return InvalidArgument("override '" + std::string(assignment) + "': unknown section '" +
                             std::string(lhs.substr(0, dot)) + "'");
    }
    return view->SetFromText(lhs.substr(dot + 1), value);
  }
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
  if (owner == nullptr) return InvalidArgument("override '" + std::string(assignment) + "': unknown parameter");
  return owner->SetFromText(lhs, value);
}

std::string ConfigToYaml(const std::vector<ConfigView>& views, bool with_comments) {
  std::string out;
  for (const auto& view : views) {
    out += view.section() + ":\n";
    for (const auto& f : view.fields()) {
      if (with_comments) out += "  # " + f.info->description + " (" + RangeComment(*f.info) + ")\n";
      std::string value = view.GetText(f);
      if (f.info->type == FieldType::kString || f.info->type == FieldType::kChoice) value = QuoteIfNeeded(value);
      out += "  " + f.info->key + ": " + value + "\n";
    }
  }
  return out;
}

Status SaveConfigYamlFile(const std::string& path, const std::vector<ConfigView>& views, bool with_comments) {
  return WriteFileAtomic(path, ConfigToYaml(views, with_comments));
}

}  // namespace locstudio
