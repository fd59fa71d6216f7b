#include "engine/io/nav2_params.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>

#include "engine/core/file_util.h"
#include "engine/core/yaml_emit.h"
#include "engine/core/yaml_keys.h"

namespace locstudio {

namespace {

// nav2 (and ROS 1 amcl) keys that have no meaning for an offline run.
constexpr std::string_view kIgnoredKeys[] = {
    "always_reset_initial_pose",
    "base_frame_id",
    "bond_heartbeat_period",
    "first_map_only",
    "global_frame_id",
    "gui_publish_rate",
    "initial_cov_aa",
    "initial_cov_xx",
    "initial_cov_yy",
    "initial_pose",
    "initial_pose_a",
    "initial_pose_x",
    "initial_pose_y",
    "introspection_mode",
    "map_topic",
    "odom_frame_id",
    "qos_overrides",
    "restore_defaults",
    "save_pose_rate",
    "scan_topic",
    "selective_resampling",
    "service_introspection_mode",
    "set_initial_pose",
    "tf_broadcast",
    "transform_tolerance",
    "use_map_topic",
    "use_sim_time",
};

// nav2 / ROS 1 spelling -> our AMCL field.
struct Rename {
  std::string_view from, to;
};
constexpr std::size_t kNav2Renames = 6;  // the first ones are nav2's own spellings (the writer's)
constexpr Rename kRenames[] = {
    {"z_hit", "laser_z_hit"},
    {"z_short", "laser_z_short"},
    {"z_max", "laser_z_max"},
    {"z_rand", "laser_z_rand"},
    {"sigma_hit", "laser_sigma_hit"},
    {"lambda_short", "laser_lambda_short"},
    {"laser_max_beams", "max_beams"},
    {"kld_err", "pf_err"},
    {"kld_z", "pf_z"},
    {"odom_alpha1", "alpha1"},
    {"odom_alpha2", "alpha2"},
    {"odom_alpha3", "alpha3"},
    {"odom_alpha4", "alpha4"},
    {"odom_alpha5", "alpha5"},
    {"odom_model_type", "robot_model_type"},
};

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// nav2 / ROS 1 values -> ours.
std::string MapValue(const std::string& key, const std::string& value) {
  if (key == "robot_model_type") {
    if (value == "nav2_amcl::DifferentialMotionModel" || value == "diff" || value == "diff-corrected") {
      return "differential";
    }
    if (value == "nav2_amcl::OmniMotionModel" || value == "omni" || value == "omni-corrected") {
      return "omnidirectional";
    }
  }
  return value;
}

// The value of `map`'s key `a` or `b` (none when neither is there); a key
// given twice, or both spellings, is an error. (std::optional: assigning
// to a YAML::Node would write into the node it refers to.)
Status FindChild(const YAML::Node& map, const std::string& source, const std::string& name, std::string_view a,
                 std::string_view b, std::optional<YAML::Node>* child) {
  child->reset();
  return ForEachYamlKey(map, source, name, [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
    if (key != a && key != b) return Status::Ok();
    if (child->has_value()) {
      return ParseError(source, YamlLine(k), "both '" + std::string(a) + "' and '" + std::string(b) + "' are given");
    }
    child->emplace(v);
    return Status::Ok();
  });
}

Status Apply(const YAML::Node& params, const std::string& source, ConfigView& view, std::vector<std::string>* ignored) {
  std::map<std::string, std::string> applied;  // field -> the key that set it
  return ForEachYamlKey(
      params, source, "amcl.ros__parameters",
      [&](const YAML::Node& k, const std::string& name, const YAML::Node& v) -> Status {
        if (std::find(std::begin(kIgnoredKeys), std::end(kIgnoredKeys), name) != std::end(kIgnoredKeys)) {
          if (ignored != nullptr) ignored->push_back(name);
          return Status::Ok();
        }
        std::string key = name;
        for (const auto& r : kRenames) {
          if (key == r.from) key = std::string(r.to);
        }
        const BoundField* field = view.Find(key);
        if (field == nullptr) {
          return ParseError(
              source, YamlLine(k),
              "unknown amcl parameter '" + name + "' (not a nav2_amcl parameter this filter knows or ignores)");
        }
        if (const auto [it, fresh] = applied.emplace(key, name); !fresh) {
          return ParseError(source, YamlLine(k),
                            "amcl." + name + " sets " + key + ", which '" + it->second + "' already set");
        }
        if (!v.IsScalar()) return ParseError(source, YamlLine(v), "amcl." + name + ": expected a single value");
        std::string value = MapValue(key, v.Scalar());
        if (field->info->type == FieldType::kBool) value = Lower(value);  // YAML/ROS "True"
        Status s = view.SetFromText(key, value);
        if (!s.ok()) return ParseError(source, YamlLine(v), s.message());
        return Status::Ok();
      });
}

// The values of `view`'s fields, to put back when a later one fails.
std::vector<std::string> Snapshot(const ConfigView& view) {
  std::vector<std::string> values;
  for (const BoundField& f : view.fields()) values.push_back(view.GetText(f));
  return values;
}

void Restore(ConfigView& view, const std::vector<std::string>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) (void)view.SetFromText(view.fields()[i].info->key, values[i]);
}

}  // namespace

bool IsNav2ParamsFile(const std::string& path) {
  auto text = ReadFileToString(path, kMaxConfigFileBytes);
  if (!text.ok()) return false;
  try {
    const YAML::Node root = YAML::Load(*text);
    if (!root.IsMap()) return false;
    for (const auto& node : root) {
      if (node.second.IsMap() && node.second["ros__parameters"]) return true;
    }
  } catch (const YAML::Exception&) {
  }
  return false;
}

Status LoadNav2AmclParamsText(std::string_view text, const std::string& source, ConfigView& view,
                              std::vector<std::string>* ignored) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    if (!root.IsMap()) return ParseError(source, YamlLine(root), "expected a mapping of nav2 nodes at the top level");
    std::optional<YAML::Node> amcl, params;
    LS_RETURN_IF_ERROR(FindChild(root, source, "", "amcl", "/amcl", &amcl));
    if (!amcl) return ParseError(source, 0, "no 'amcl:' node (expected amcl: ros__parameters: {...})");
    if (!amcl->IsMap()) return ParseError(source, YamlLine(*amcl), "'amcl' must be a mapping with ros__parameters");
    LS_RETURN_IF_ERROR(FindChild(*amcl, source, "amcl", "ros__parameters", "ros__parameters", &params));
    if (!params) return ParseError(source, YamlLine(*amcl), "'amcl' has no 'ros__parameters:' mapping");
    if (params->IsNull()) return Status::Ok();
    if (!params->IsMap()) return ParseError(source, YamlLine(*params), "'amcl.ros__parameters' must be a mapping");
    const std::vector<std::string> before = Snapshot(view);  // all or nothing
    std::vector<std::string> skipped;
    if (Status s = Apply(*params, source, view, &skipped); !s.ok()) {
      Restore(view, before);
      return s;
    }
    if (ignored != nullptr) *ignored = std::move(skipped);
    return Status::Ok();
  } catch (const YAML::Exception& e) {
    return ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
}

std::string Nav2AmclParamsText(const ConfigView& amcl, const std::vector<std::string>& comment) {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << YAML::BeginMap << YAML::Key << "amcl" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "ros__parameters" << YAML::Value << YAML::BeginMap;
  for (const BoundField& f : amcl.fields()) {
    std::string key = f.info->key;
    for (std::size_t i = 0; i < kNav2Renames; ++i) {
      if (key == kRenames[i].to) key = std::string(kRenames[i].from);
    }
    std::string value = amcl.GetText(f);
    if (key == "robot_model_type") {
      value = value == "omnidirectional" ? "nav2_amcl::OmniMotionModel" : "nav2_amcl::DifferentialMotionModel";
    }
    out << YAML::Key << key << YAML::Value << value;
  }
  out << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  std::string head;
  for (const std::string& line : comment) head += "# " + line + "\n";
  return head + YamlText(out);
}

Status WriteNav2AmclParams(const std::string& path, const ConfigView& amcl, const std::vector<std::string>& comment) {
  return WriteFileAtomic(path, Nav2AmclParamsText(amcl, comment));
}

Status LoadNav2AmclParams(const std::string& path, ConfigView& amcl, std::vector<std::string>* ignored) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path, kMaxConfigFileBytes));
  return LoadNav2AmclParamsText(text, path, amcl, ignored);
}

}  // namespace locstudio
