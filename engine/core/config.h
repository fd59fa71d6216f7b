#pragma once
// Config structs with a field table.
//
// Every component has a `FooConfig` struct with defaults in its members and
// a static table of its fields (key, member, unit, range, description):
//
//   struct AssociationConfig {
//     double max_difference_s = 0.02;
//     static const FieldTable<AssociationConfig>& Fields();
//     Status Validate() const;  // cross-field checks; ranges are automatic
//   };
//
//   const FieldTable<AssociationConfig>& AssociationConfig::Fields() {
//     static const auto table = FieldTable<AssociationConfig>()
//       .Double("max_difference", &AssociationConfig::max_difference_s, "s", 0, 10,
//               "largest stamp difference of an associated pair");
//     return table;
//   }
//
// That one table drives strict YAML load/save, `section.key=value` overrides
// (config_io.h), the GUI's parameter panel, sweeps and the generated
// defaults.yaml. Code that does not know the struct works on a ConfigView:
// the struct's fields bound to one instance.

#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

enum class FieldType { kDouble, kInt, kBool, kString, kChoice };

struct FieldInfo {
  std::string key;
  FieldType type = FieldType::kDouble;
  std::string unit;  // "m", "rad", "s", "" for none
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // kChoice only
  std::string description;
};

using FieldRef = std::variant<double*, int*, bool*, std::string*>;

struct BoundField {
  const FieldInfo* info = nullptr;
  FieldRef ref;
};

// One config instance seen through its field table, under a section name
// ("amcl", "evaluate"). Cheap to copy; does not own the instance.
class ConfigView {
 public:
  ConfigView(std::string section, std::vector<BoundField> fields)
      : section_(std::move(section)), fields_(std::move(fields)) {}

  const std::string& section() const { return section_; }
  const std::vector<BoundField>& fields() const { return fields_; }
  const BoundField* Find(std::string_view key) const;

  // The current value as text, in the form SetFromText accepts.
  std::string GetText(const BoundField& field) const;
  // Parses, type-checks and range-checks `value` (surrounding spaces are
  // ignored, except in a string field, which takes `value` verbatim); on
  // error the member is left unchanged and the message names section.key
  // and what was expected.
  Status SetFromText(std::string_view key, std::string_view value);
  // Checks every field against its range and choices.
  Status CheckRanges() const;

 private:
  std::string section_;
  std::vector<BoundField> fields_;
};

template <typename C>
class FieldTable {
 public:
  FieldTable& Double(std::string key, double C::*member, std::string unit, double min, double max,
                     std::string description) {
    return Add({std::move(key), FieldType::kDouble, std::move(unit), min, max, {}, std::move(description)},
               member);
  }
  FieldTable& Int(std::string key, int C::*member, std::string unit, int min, int max, std::string description) {
    return Add({std::move(key), FieldType::kInt, std::move(unit), static_cast<double>(min),
                static_cast<double>(max), {}, std::move(description)},
               member);
  }
  FieldTable& Bool(std::string key, bool C::*member, std::string description) {
    return Add({std::move(key), FieldType::kBool, "", 0, 1, {}, std::move(description)}, member);
  }
  FieldTable& String(std::string key, std::string C::*member, std::string description) {
    return Add({std::move(key), FieldType::kString, "", 0, 0, {}, std::move(description)}, member);
  }
  FieldTable& Choice(std::string key, std::string C::*member, std::vector<std::string> choices,
                     std::string description) {
    return Add({std::move(key), FieldType::kChoice, "", 0, 0, std::move(choices), std::move(description)},
               member);
  }

  const std::vector<FieldInfo>& infos() const { return infos_; }

  ConfigView Bind(std::string section, C& config) const {
    std::vector<BoundField> bound;
    bound.reserve(infos_.size());
    for (std::size_t i = 0; i < infos_.size(); ++i) {
      bound.push_back({&infos_[i], std::visit([&](auto m) -> FieldRef { return &(config.*m); }, members_[i])});
    }
    return {std::move(section), std::move(bound)};
  }

 private:
  using Member = std::variant<double C::*, int C::*, bool C::*, std::string C::*>;
  FieldTable& Add(FieldInfo info, Member member) {
    infos_.push_back(std::move(info));
    members_.push_back(member);
    return *this;
  }
  std::vector<FieldInfo> infos_;
  std::vector<Member> members_;
};

// View of `config` through its table under `section`.
template <typename C>
ConfigView Bind(std::string section, C& config) {
  return C::Fields().Bind(std::move(section), config);
}

// Range/choice checks from the table, then the struct's own Validate().
template <typename C>
Status ValidateConfig(const C& config, const std::string& section) {
  C copy = config;  // Bind needs a mutable instance; values are only read
  LS_RETURN_IF_ERROR(Bind(section, copy).CheckRanges());
  Status s = config.Validate();
  if (!s.ok()) return InvalidArgument(section + "." + s.message());
  return Status::Ok();
}

}  // namespace locstudio
