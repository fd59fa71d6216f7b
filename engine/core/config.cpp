#include "engine/core/config.h"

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

}  // namespace

const BoundField* ConfigView::Find(std::string_view key) const {
  for (const auto& f : fields_) {
    if (f.info->key == key) return &f;
  }
  return nullptr;
}

std::string ConfigView::GetText(const BoundField& field) const {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) return FormatDouble(*p);
        if constexpr (std::is_same_v<T, int>) return std::to_string(*p);
        if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        if constexpr (std::is_same_v<T, std::string>) return *p;
      },
      field.ref);
}

Status ConfigView::SetFromText(std::string_view key, std::string_view raw) {
  const BoundField* field = Find(key);
  const std::string name = section_ + "." + std::string(key);
  if (field == nullptr) {
    std::string known;
    for (const auto& f : fields_) known += (known.empty() ? "" : ", ") + f.info->key;
    return InvalidArgument("unknown parameter '" + name + "' (known: " + known + ")");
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
    case FieldType::kChoice: {
      std::string options;
      for (const auto& c : info.choices) {
        if (c == value) {
          *std::get<std::string*>(field->ref) = value;
          return Status::Ok();
        }
        options += (options.empty() ? "" : ", ") + c;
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
