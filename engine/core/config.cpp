#include "engine/core/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace locstudio {

namespace {

std::string FormatDouble(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round-trip
  if (ec != std::errc()) return std::to_string(v);
  return std::string(buf, end);
}

std::string RangeText(const FieldInfo& info) {
  std::string lo = std::isinf(info.min) ? "-inf" : FormatDouble(info.min);
  std::string hi = std::isinf(info.max) ? "inf" : FormatDouble(info.max);
  return "[" + lo + ", " + hi + "]";
}

std::string Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

// The keys an unknown `key` may have meant: those of the deepest group
// (dotted prefix) of `key` that exists, relative to it; at the top level,
// the plain keys and each group once as "group.*".
std::string KnownKeysFor(const std::vector<BoundField>& fields, std::string_view key) {
  std::string group(key);
  for (;;) {
    const auto dot = group.rfind('.');
    group = dot == std::string::npos ? std::string() : group.substr(0, dot);
    const std::string prefix = group.empty() ? "" : group + ".";
    std::string known;
    std::vector<std::string> groups;
    for (const auto& f : fields) {
      const std::string& k = f.info->key;
      if (k.compare(0, prefix.size(), prefix) != 0) continue;
      std::string rest = k.substr(prefix.size());
      const auto sub = rest.find('.');
      if (sub != std::string::npos) {
        rest = rest.substr(0, sub) + ".*";
        if (std::find(groups.begin(), groups.end(), rest) != groups.end()) continue;
        groups.push_back(rest);
      }
      known += (known.empty() ? "" : ", ") + rest;
    }
    if (!known.empty() || group.empty()) return group.empty() ? known : group + ".{" + known + "}";
  }
}

}  // namespace

const BoundField* ConfigView::Find(std::string_view key) const {
  for (const auto& f : fields_) {
    if (f.info->key == key) return &f;
  }
  return nullptr;
}

bool ConfigView::HasGroup(std::string_view prefix) const {
  for (const auto& f : fields_) {
    const std::string& k = f.info->key;
    if (k.size() > prefix.size() && k[prefix.size()] == '.' && std::string_view(k).substr(0, prefix.size()) == prefix) {
      return true;
    }
  }
  return false;
}

std::string ConfigView::GetText(const BoundField& field) const {
  return std::visit(
      [&field](auto p) -> std::string {
        using T = decltype(p);
        if constexpr (std::is_same_v<T, double*>) return FormatDouble(*p);
        if constexpr (std::is_same_v<T, int*>) return std::to_string(*p);
        if constexpr (std::is_same_v<T, bool*>) return *p ? "true" : "false";
        if constexpr (std::is_same_v<T, std::string*>) return *p;
        if constexpr (std::is_same_v<T, EnumRef>) {
          const int v = p.get(p.member);
          const FieldInfo& info = *field.info;
          for (std::size_t i = 0; i < info.enum_values.size(); ++i) {
            if (info.enum_values[i] == v) return info.choices[i];
          }
          return std::to_string(v);  // not a named value: CheckRanges reports it
        }
      },
      field.ref);
}

Status ConfigView::SetFromText(std::string_view key, std::string_view raw) {
  const BoundField* field = Find(key);
  const std::string name = section_ + "." + std::string(key);
  if (field == nullptr) {
    return InvalidArgument("unknown parameter '" + name + "' (known: " + KnownKeysFor(fields_, key) + ")");
  }
  const FieldInfo& info = *field->info;
  const std::string value = Trim(raw);
  switch (info.type) {
    case FieldType::kDouble: {
      double v = 0;
      auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || ec != std::errc() || end != value.data() + value.size() || !std::isfinite(v)) {
        return InvalidArgument(name + ": expected a number, got '" + value + "'");
      }
      if (v < info.min || v > info.max) {
        return InvalidArgument(name + " = " + value + " is outside its range " + RangeText(info) +
                               (info.unit.empty() ? "" : " " + info.unit));
      }
      *std::get<double*>(field->ref) = v;
      return Status::Ok();
    }
    case FieldType::kInt: {
      long long v = 0;
      auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (value.empty() || ec != std::errc() || end != value.data() + value.size()) {
        return InvalidArgument(name + ": expected an integer, got '" + value + "'");
      }
      if (static_cast<double>(v) < info.min || static_cast<double>(v) > info.max) {
        return InvalidArgument(name + " = " + value + " is outside its range " + RangeText(info));
      }
      *std::get<int*>(field->ref) = static_cast<int>(v);
      return Status::Ok();
    }
    case FieldType::kBool: {
      if (value == "true" || value == "1" || value == "yes" || value == "on") {
        *std::get<bool*>(field->ref) = true;
      } else if (value == "false" || value == "0" || value == "no" || value == "off") {
        *std::get<bool*>(field->ref) = false;
      } else {
        return InvalidArgument(name + ": expected true or false, got '" + value + "'");
      }
      return Status::Ok();
    }
    case FieldType::kString:  // verbatim: a title or path may begin or end with a space
      *std::get<std::string*>(field->ref) = std::string(raw);
      return Status::Ok();
    case FieldType::kChoice:
    case FieldType::kEnum: {
      std::string options;
      for (std::size_t i = 0; i < info.choices.size(); ++i) {
        if (info.choices[i] == value) {
          if (info.type == FieldType::kEnum) {
            const EnumRef& e = std::get<EnumRef>(field->ref);
            e.set(e.member, info.enum_values[i]);
          } else {
            *std::get<std::string*>(field->ref) = value;
          }
          return Status::Ok();
        }
        options += (options.empty() ? "" : ", ") + info.choices[i];
      }
      return InvalidArgument(name + ": expected one of " + options + ", got '" + value + "'");
    }
  }
  return InvalidArgument(name + ": unhandled field type");
}

Status ConfigView::CheckRanges() const {
  for (const auto& f : fields_) {
    const FieldInfo& info = *f.info;
    double v = 0;
    if (info.type == FieldType::kDouble) {
      v = *std::get<double*>(f.ref);
      if (!std::isfinite(v)) return InvalidArgument(section_ + "." + info.key + " is not a finite number");
    } else if (info.type == FieldType::kInt) {
      v = *std::get<int*>(f.ref);
    } else if (info.type == FieldType::kChoice) {
      const std::string& s = *std::get<std::string*>(f.ref);
      bool found = false;
      for (const auto& c : info.choices) found = found || c == s;
      if (!found) return InvalidArgument(section_ + "." + info.key + " = '" + s + "' is not a known choice");
      continue;
    } else if (info.type == FieldType::kEnum) {
      const EnumRef& e = std::get<EnumRef>(f.ref);
      const int value = e.get(e.member);
      bool found = false;
      for (const int c : info.enum_values) found = found || c == value;
      if (!found) {
        return InvalidArgument(section_ + "." + info.key + " = " + std::to_string(value) + " is not a known choice");
      }
      continue;
    } else {
      continue;
    }
    if (v < info.min || v > info.max) {
      return InvalidArgument(section_ + "." + info.key + " = " + GetText(f) + " is outside its range " +
                             RangeText(info));
    }
  }
  return Status::Ok();
}

}  // namespace locstudio
