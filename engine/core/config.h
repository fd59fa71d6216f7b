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
//
// Field kinds: numbers (range-checked), bools, free text, choices of a
// string member (Choice) and choices of an enum member (Enum: the table maps
// the names users write to the enum's values, so code switches on the enum
// and files keep the names). A config that embeds another's struct lists it
// with Nested("lidar_odom", &C::lidar_odom): the embedded table's fields
// appear under dotted keys ("lidar_odom.search.linear_window"), nested as
// deep as the tables are, and the embedded struct's Validate() runs as part
// of the outer one's. Include(&C::member) adds a member struct's fields
// under their own keys.

#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

enum class FieldType { kDouble, kInt, kBool, kString, kChoice, kEnum };

struct FieldInfo {
  std::string key;  // dotted for a nested struct's field: "lidar_odom.search.linear_window"
  FieldType type = FieldType::kDouble;
  std::string unit;  // "m", "rad", "s", "" for none
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // kChoice, kEnum: the names users write
  std::vector<int> enum_values;      // kEnum: the value of each choice, in the same order
  std::string description;

  bool has_choices() const { return type == FieldType::kChoice || type == FieldType::kEnum; }
};

// An enum member seen through the int values of its choices.
struct EnumRef {
  void* member = nullptr;
  int (*get)(const void* member) = nullptr;
  void (*set)(void* member, int value) = nullptr;
};

using FieldRef = std::variant<double*, int*, bool*, std::string*, EnumRef>;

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
  // Whether some field's key starts with `prefix` + "." (a nested group).
  bool HasGroup(std::string_view prefix) const;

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
    return Add({std::move(key), FieldType::kDouble, std::move(unit), min, max, {}, {}, std::move(description)},
               Direct(member));
  }
  FieldTable& Int(std::string key, int C::*member, std::string unit, int min, int max, std::string description) {
    return Add({std::move(key),
                FieldType::kInt,
                std::move(unit),
                static_cast<double>(min),
                static_cast<double>(max),
                {},
                {},
                std::move(description)},
               Direct(member));
  }
  FieldTable& Bool(std::string key, bool C::*member, std::string description) {
    return Add({std::move(key), FieldType::kBool, "", 0, 1, {}, {}, std::move(description)}, Direct(member));
  }
  FieldTable& String(std::string key, std::string C::*member, std::string description) {
    return Add({std::move(key), FieldType::kString, "", 0, 0, {}, {}, std::move(description)}, Direct(member));
  }
  FieldTable& Choice(std::string key, std::string C::*member, std::vector<std::string> choices,
                     std::string description) {
    return Add({std::move(key), FieldType::kChoice, "", 0, 0, std::move(choices), {}, std::move(description)},
               Direct(member));
  }
  // An enum member (of C or of a base of C) and the name of each value.
  template <typename E, typename Base>
  FieldTable& Enum(std::string key, E Base::*member, std::vector<std::pair<std::string, E>> names,
                   std::string description) {
    static_assert(std::is_enum_v<E>, "Enum() needs an enum member");
    static_assert(std::is_base_of_v<Base, C>, "Enum() needs a member of the config or of a base of it");
    FieldInfo info{std::move(key), FieldType::kEnum, "", 0, 0, {}, {}, std::move(description)};
    for (auto& [name, value] : names) {
      info.choices.push_back(std::move(name));
      info.enum_values.push_back(static_cast<int>(value));
    }
    E C::*m = member;
    return Add(std::move(info), [m](C& c) -> FieldRef { return EnumRef{&(c.*m), &GetEnum<E>, &SetEnum<E>}; });
  }
  // The fields of an embedded config S (S::Fields()) under "prefix.", and
  // S::Validate() (with its own nested checks) as part of ValidateNested().
  template <typename S>
  FieldTable& Nested(const std::string& prefix, S C::*member) {
    return AddStruct(prefix + ".", prefix + ".", member);
  }
  // The fields of a member struct S under their own keys.
  template <typename S>
  FieldTable& Include(S C::*member) {
    return AddStruct("", "", member);
  }

  const std::vector<FieldInfo>& infos() const { return infos_; }

  ConfigView Bind(std::string section, C& config) const {
    std::vector<BoundField> bound;
    bound.reserve(infos_.size());
    for (std::size_t i = 0; i < infos_.size(); ++i) bound.push_back({&infos_[i], BindField(i, config)});
    return {std::move(section), std::move(bound)};
  }
  FieldRef BindField(std::size_t i, C& config) const { return binders_[i](config); }

  // The Validate() of every struct added with Nested / Include; the message
  // names the field by its dotted key ("lidar_odom.match.max_distance: ...").
  Status ValidateNested(const C& config) const {
    for (const auto& check : nested_checks_) LS_RETURN_IF_ERROR(check(config));
    return Status::Ok();
  }

 private:
  using Binder = std::function<FieldRef(C&)>;

  template <typename T>
  static Binder Direct(T C::*member) {
    return [member](C& c) -> FieldRef { return &(c.*member); };
  }
  template <typename E>
  static int GetEnum(const void* member) {
    return static_cast<int>(*static_cast<const E*>(member));
  }
  template <typename E>
  static void SetEnum(void* member, int value) {
    *static_cast<E*>(member) = static_cast<E>(value);
  }

  template <typename S>
  FieldTable& AddStruct(const std::string& key_prefix, const std::string& message_prefix, S C::*member) {
    const FieldTable<S>* inner = &S::Fields();  // a function-local static: outlives this table
    for (std::size_t i = 0; i < inner->infos().size(); ++i) {
      FieldInfo info = inner->infos()[i];
      info.key = key_prefix + info.key;
      Add(std::move(info), [member, inner, i](C& c) { return inner->BindField(i, c.*member); });
    }
    nested_checks_.push_back([member, inner, message_prefix](const C& c) -> Status {
      Status s = inner->ValidateNested(c.*member);
      if (s.ok()) s = (c.*member).Validate();
      if (!s.ok()) return InvalidArgument(message_prefix + s.message());
      return Status::Ok();
    });
    return *this;
  }

  FieldTable& Add(FieldInfo info, Binder binder) {
    infos_.push_back(std::move(info));
    binders_.push_back(std::move(binder));
    return *this;
  }
  std::vector<FieldInfo> infos_;
  std::vector<Binder> binders_;
  std::vector<std::function<Status(const C&)>> nested_checks_;
};

// View of `config` through its table under `section`.
template <typename C>
ConfigView Bind(std::string section, C& config) {
  return C::Fields().Bind(std::move(section), config);
}

// Range/choice checks from the table, then the embedded structs' Validate()
// and the struct's own.
template <typename C>
Status ValidateConfig(const C& config, const std::string& section) {
  C copy = config;  // Bind needs a mutable instance; values are only read
  LS_RETURN_IF_ERROR(Bind(section, copy).CheckRanges());
  Status s = C::Fields().ValidateNested(config);
  if (s.ok()) s = config.Validate();
  if (!s.ok()) return InvalidArgument(section + "." + s.message());
  return Status::Ok();
}

}  // namespace locstudio
