#include "engine/mcl/nav2_params.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>

#include "engine/core/file_util.h"

namespace locstudio {

namespace {

// nav2 (and ROS 1 amcl) keys that have no meaning for an offline run.
constexpr std::string_view kIgnoredKeys[] = {
    "always_reset_initial_pose", "base_frame_id", "bond_heartbeat_period", "first_map_only", "global_frame_id",
    "gui_publish_rate", "initial_cov_aa", "initial_cov_xx", "initial_cov_yy", "initial_pose", "initial_pose_a",
    "initial_pose_x", "initial_pose_y", "introspection_mode", "map_topic", "odom_frame_id", "qos_overrides",
    "restore_defaults", "save_pose_rate", "scan_topic", "selective_resampling", "service_introspection_mode",
    "set_initial_pose", "tf_broadcast", "transform_tolerance", "use_map_topic", "use_sim_time",
};

// nav2 / ROS 1 spelling -> AmclConfig field.
struct Rename {
  std::string_view from, to;
};
constexpr Rename kRenames[] = {
    {"z_hit", "laser_z_hit"},       {"z_short", "laser_z_short"},     {"z_max", "laser_z_max"},
    {"z_rand", "laser_z_rand"},     {"sigma_hit", "laser_sigma_hit"}, {"lambda_short", "laser_lambda_short"},
    {"laser_max_beams", "max_beams"}, {"kld_err", "pf_err"},          {"kld_z", "pf_z"},
    {"odom_alpha1", "alpha1"},      {"odom_alpha2", "alpha2"},        {"odom_alpha3", "alpha3"},
    {"odom_alpha4", "alpha4"},      {"odom_alpha5", "alpha5"},        {"odom_model_type", "robot_model_type"},
};

long LineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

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

const YAML::Node* FindChild(const YAML::Node& map, std::string_view a, std::string_view b, YAML::Node* storage) {
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && (kv.first.Scalar() == a || kv.first.Scalar() == b)) {
      *storage = kv.second;
      return storage;
    }
  }
  return nullptr;
}

Status Apply(const YAML::Node& params, const std::string& source, AmclConfig* config,
             std::vector<std::string>* ignored) {
  ConfigView view = Bind("amcl", *config);
  for (const auto& kv : params) {
    const long line = LineOf(kv.first);
    if (!kv.first.IsScalar()) return ParseError(source, line, "expected an amcl parameter name");
    std::string key = kv.first.Scalar();
    if (std::find(std::begin(kIgnoredKeys), std::end(kIgnoredKeys), key) != std::end(kIgnoredKeys)) {
      if (ignored != nullptr) ignored->push_back(key);
      continue;
    }
    for (const auto& r : kRenames) {
      if (key == r.from) key = std::string(r.to);
    }
    const BoundField* field = view.Find(key);
    if (field == nullptr) {
      return ParseError(source, line,
                        "unknown amcl parameter '" + kv.first.Scalar() +
                            "' (not a nav2_amcl parameter this filter knows or ignores)");
    }
    if (!kv.second.IsScalar()) {
      return ParseError(source, LineOf(kv.second), "amcl." + kv.first.Scalar() + ": expected a single value");
    }
    std::string value = MapValue(key, kv.second.Scalar());
    if (field->info->type == FieldType::kBool) value = Lower(value);  // YAML/ROS "True"
    Status s = view.SetFromText(key, value);
    if (!s.ok()) return ParseError(source, LineOf(kv.second), s.message());
  }
  return Status::Ok();
}

}  // namespace

Status LoadNav2AmclParamsText(std::string_view text, const std::string& source, AmclConfig* config,
                              std::vector<std::string>* ignored) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    if (!root.IsMap()) return ParseError(source, LineOf(root), "expected a mapping of nav2 nodes at the top level");
    YAML::Node amcl_storage, params_storage;
    const YAML::Node* amcl = FindChild(root, "amcl", "/amcl", &amcl_storage);
    if (amcl == nullptr) return ParseError(source, 0, "no 'amcl:' node (expected amcl: ros__parameters: {...})");
    if (!amcl->IsMap()) return ParseError(source, LineOf(*amcl), "'amcl' must be a mapping with ros__parameters");
    const YAML::Node* params = FindChild(*amcl, "ros__parameters", "ros__parameters", &params_storage);
    if (params == nullptr) return ParseError(source, LineOf(*amcl), "'amcl' has no 'ros__parameters:' mapping");
    if (params->IsNull()) return Status::Ok();
    if (!params->IsMap()) return ParseError(source, LineOf(*params), "'amcl.ros__parameters' must be a mapping");
    AmclConfig candidate = *config;  // all or nothing
    std::vector<std::string> skipped;
    LS_RETURN_IF_ERROR(Apply(*params, source, &candidate, &skipped));
    *config = candidate;
    if (ignored != nullptr) *ignored = std::move(skipped);
    return Status::Ok();
  } catch (const YAML::Exception& e) {
    return ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
}

Status LoadNav2AmclParams(const std::string& path, AmclConfig* config, std::vector<std::string>* ignored) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return LoadNav2AmclParamsText(text, path, config, ignored);
}

}  // namespace locstudio
