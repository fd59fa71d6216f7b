// Strict reader of scenario YAML files (layout in scenario.h). The flat
// sections go through the config field tables; the nested lists are read
// here. Every error names the file and the line; yaml-cpp's exceptions stay
// inside this file.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/yaml_keys.h"
#include "engine/sim/scenario.h"

namespace locstudio {

namespace {

class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  Status Error(const YAML::Node& node, const std::string& what) const {
    return ParseError(file_, YamlLine(node), what);
  }

  Expected<double> Number(const YAML::Node& node, const std::string& name, double lo, double hi) const {
    if (!node.IsScalar()) return Error(node, name + ": expected a number");
    const auto v = ParseDouble(node.Scalar());
    if (!v) return Error(node, name + ": expected a number, got '" + node.Scalar() + "'");
    if (*v < lo || *v > hi) {
      return Error(node, name + " = " + node.Scalar() + " is outside [" + Text(lo) + ", " + Text(hi) + "]");
    }
    return *v;
  }

  Expected<int> Integer(const YAML::Node& node, const std::string& name, long long lo, long long hi) const {
    if (!node.IsScalar()) return Error(node, name + ": expected an integer");
    const auto v = ParseInt(node.Scalar());
    if (!v) return Error(node, name + ": expected an integer, got '" + node.Scalar() + "'");
    if (*v < lo || *v > hi) {
      return Error(
          node, name + " = " + node.Scalar() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(*v);
  }

  Expected<bool> Bool(const YAML::Node& node, const std::string& name) const {
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    return Error(node, name + ": expected true or false");
  }

  Expected<std::string> Choice(const YAML::Node& node, const std::string& name,
                               const std::vector<std::string>& choices) const {
    std::string list;
    for (const auto& c : choices) {
      if (node.IsScalar() && node.Scalar() == c) return c;
      list += (list.empty() ? "" : ", ") + c;
    }
    return Error(node, name + ": expected one of " + list + (node.IsScalar() ? ", got '" + node.Scalar() + "'" : ""));
  }

  // A flow list of exactly n numbers: [x, y] or [xmin, ymin, xmax, ymax].
  Expected<std::vector<double>> Numbers(const YAML::Node& node, const std::string& name, std::size_t n,
                                        const char* shape) const {
    if (!node.IsSequence() || node.size() != n) return Error(node, name + ": expected " + shape);
    std::vector<double> out;
    for (const auto& item : node) {
      LS_ASSIGN_OR_RETURN(const double v, Number(item, name, -kMaxCoordinate, kMaxCoordinate));
      out.push_back(v);
    }
    return out;
  }

  Expected<Eigen::Vector2d> Point(const YAML::Node& node, const std::string& name) const {
    LS_ASSIGN_OR_RETURN(const auto v, Numbers(node, name, 2, "a point [x, y]"));
    return Eigen::Vector2d(v[0], v[1]);
  }

  Expected<std::vector<Eigen::Vector2d>> Points(const YAML::Node& node, const std::string& name) const {
    if (!node.IsSequence() || node.size() == 0) return Error(node, name + ": expected a list of points [[x, y], ...]");
    std::vector<Eigen::Vector2d> out;
    for (const auto& item : node) {
      LS_ASSIGN_OR_RETURN(const auto p, Point(item, name));
      out.push_back(p);
    }
    return out;
  }

  // Calls fn(key, value) for each entry of a mapping (ForEachYamlKey).
  Status ForEachKey(const YAML::Node& node, const std::string& name,
                    const std::function<Status(const std::string&, const YAML::Node&)>& fn) const {
    return ForEachYamlKey(node, file_, name,
                          [&](const YAML::Node&, const std::string& key, const YAML::Node& v) { return fn(key, v); });
  }

  Status Unknown(const YAML::Node& key_node, const std::string& name, const std::string& key, const char* known) const {
    return Error(key_node, "unknown key '" + name + "." + key + "' (known: " + known + ")");
  }

  static constexpr double kMaxCoordinate = 1e5;

 private:
  static std::string Text(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  const std::string& file_;
};

// The line of the key `key` in mapping `node` (for errors about a value).
YAML::Node KeyNode(const YAML::Node& node, const std::string& key) {
  for (const auto& kv : node) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.first;
  }
  return node;
}

Status ReadWall(const Reader& r, const YAML::Node& node, const std::string& name, Scenario& sc) {
  if (node.IsSequence()) {
    LS_ASSIGN_OR_RETURN(const auto v, r.Numbers(node, name, 4, "a segment [x0, y0, x1, y1]"));
    sc.walls.push_back({{v[0], v[1]}, {v[2], v[3]}, "", WallChange::kNone});
    return Status::Ok();
  }
  std::vector<Eigen::Vector2d> points;
  bool closed = false, has_points = false, has_box = false;
  std::string appearance;
  WallChange change = WallChange::kNone;
  LS_RETURN_IF_ERROR(r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    if (key == "points") {
      LS_ASSIGN_OR_RETURN(points, r.Points(v, name + ".points"));
      if (points.size() < 2) return r.Error(v, name + ".points: a wall needs at least two points");
      has_points = true;
    } else if (key == "box") {
      LS_ASSIGN_OR_RETURN(const auto b, r.Numbers(v, name + ".box", 4, "[xmin, ymin, xmax, ymax]"));
      if (b[2] <= b[0] || b[3] <= b[1]) return r.Error(v, name + ".box: expected min < max");
      points = {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
      closed = has_box = true;
    } else if (key == "closed") {
      LS_ASSIGN_OR_RETURN(closed, r.Bool(v, name + ".closed"));
    } else if (key == "appearance") {
      LS_ASSIGN_OR_RETURN(appearance, r.Choice(v, name + ".appearance", {"textured", "plain"}));
    } else if (key == "change") {
      LS_ASSIGN_OR_RETURN(const std::string c, r.Choice(v, name + ".change", {"none", "added", "removed"}));
      change = c == "added" ? WallChange::kAdded : c == "removed" ? WallChange::kRemoved : WallChange::kNone;
    } else {
      return r.Unknown(KeyNode(node, key), name, key, "points, box, closed, appearance, change");
    }
    return Status::Ok();
  }));
  if (has_points == has_box) return r.Error(node, name + ": give exactly one of points or box");
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    sc.walls.push_back({points[i], points[i + 1], appearance, change});
  if (closed && points.size() > 2) sc.walls.push_back({points.back(), points.front(), appearance, change});
  return Status::Ok();
}

Status ReadRegion(const Reader& r, const YAML::Node& node, const std::string& name, Scenario& sc) {
  AppearanceRegion region;
  bool has_box = false;
  LS_RETURN_IF_ERROR(r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    if (key == "box") {
      LS_ASSIGN_OR_RETURN(const auto b, r.Numbers(v, name + ".box", 4, "[xmin, ymin, xmax, ymax]"));
      if (b[2] <= b[0] || b[3] <= b[1]) return r.Error(v, name + ".box: expected min < max");
      region.min = {b[0], b[1]};
      region.max = {b[2], b[3]};
      has_box = true;
    } else if (key == "appearance") {
      LS_ASSIGN_OR_RETURN(region.appearance, r.Choice(v, name + ".appearance", {"textured", "plain"}));
    } else {
      return r.Unknown(KeyNode(node, key), name, key, "box, appearance");
    }
    return Status::Ok();
  }));
  if (!has_box) return r.Error(node, name + ": missing box");
  sc.regions.push_back(region);
  return Status::Ok();
}

Status ReadWaypoint(const Reader& r, const YAML::Node& node, const std::string& name, Scenario& sc) {
  Waypoint w;
  if (node.IsSequence()) {
    LS_ASSIGN_OR_RETURN(const auto p, r.Point(node, name));
    w.x_m = p.x();
    w.y_m = p.y();
    sc.waypoints.push_back(w);
    return Status::Ok();
  }
  bool has_x = false, has_y = false;
  LS_RETURN_IF_ERROR(r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    constexpr double kMax = Reader::kMaxCoordinate;
    if (key == "x") {
      LS_ASSIGN_OR_RETURN(w.x_m, r.Number(v, name + ".x", -kMax, kMax));
      has_x = true;
    } else if (key == "y") {
      LS_ASSIGN_OR_RETURN(w.y_m, r.Number(v, name + ".y", -kMax, kMax));
      has_y = true;
    } else if (key == "speed") {
      LS_ASSIGN_OR_RETURN(w.speed_mps, r.Number(v, name + ".speed", 0.0, 10.0));
    } else if (key == "pause") {
      LS_ASSIGN_OR_RETURN(w.pause_s, r.Number(v, name + ".pause", 0.0, 86400.0));
    } else {
      return r.Unknown(KeyNode(node, key), name, key, "x, y, speed, pause");
    }
    return Status::Ok();
  }));
  if (!has_x || !has_y) return r.Error(node, name + ": a waypoint needs x and y");
  sc.waypoints.push_back(w);
  return Status::Ok();
}

Status ReadPeopleGroup(const Reader& r, const YAML::Node& node, const std::string& name, Scenario& sc) {
  PeopleGroup g;
  bool has_start = false;
  LS_RETURN_IF_ERROR(r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    const std::string n = name + "." + key;
    if (key == "count") {
      LS_ASSIGN_OR_RETURN(g.count, r.Integer(v, n, 0, 1000));
    } else if (key == "motion") {
      LS_ASSIGN_OR_RETURN(g.motion, r.Choice(v, n, {"path", "random_walk"}));
    } else if (key == "path") {
      LS_ASSIGN_OR_RETURN(g.path, r.Points(v, n));
    } else if (key == "start") {
      LS_ASSIGN_OR_RETURN(g.start, r.Point(v, n));
      has_start = true;
    } else if (key == "spawn_box") {
      LS_ASSIGN_OR_RETURN(const auto b, r.Numbers(v, n, 4, "[xmin, ymin, xmax, ymax]"));
      if (b[2] <= b[0] || b[3] <= b[1]) return r.Error(v, n + ": expected min < max");
      g.spawn_min = {b[0], b[1]};
      g.spawn_max = {b[2], b[3]};
      g.has_spawn_box = true;
    } else if (key == "spread") {
      LS_ASSIGN_OR_RETURN(g.spread_m, r.Number(v, n, 0.0, 1000.0));
    } else if (key == "lateral_spread") {
      LS_ASSIGN_OR_RETURN(g.lateral_spread_m, r.Number(v, n, 0.0, 100.0));
    } else if (key == "speed") {
      LS_ASSIGN_OR_RETURN(g.speed_mps, r.Number(v, n, 0.0, 5.0));
    } else if (key == "speed_sigma") {
      LS_ASSIGN_OR_RETURN(g.speed_sigma_mps, r.Number(v, n, 0.0, 2.0));
    } else if (key == "radius") {
      LS_ASSIGN_OR_RETURN(g.radius_m, r.Number(v, n, 0.01, 2.0));
    } else if (key == "turn_sigma") {
      LS_ASSIGN_OR_RETURN(g.turn_sigma_rad, r.Number(v, n, 0.0, 10.0));
    } else {
      return r.Unknown(KeyNode(node, key), name, key,
                       "count, motion, path, start, spawn_box, spread, lateral_spread, speed, speed_sigma, radius, "
                       "turn_sigma");
    }
    return Status::Ok();
  }));
  if (g.motion == "path" && g.path.empty()) return r.Error(node, name + ": motion path needs a path");
  if (g.motion == "random_walk" && !g.has_spawn_box && !has_start) {
    return r.Error(node, name + ": a random walk needs a start or a spawn_box");
  }
  sc.people.push_back(std::move(g));
  return Status::Ok();
}

Status ReadCameraCover(const Reader& r, const YAML::Node& node, const std::string& name, Scenario& sc) {
  CameraCoverSpec c;
  bool has_t = false, has_duration = false;
  LS_RETURN_IF_ERROR(r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    if (key == "t") {
      LS_ASSIGN_OR_RETURN(c.t_s, r.Number(v, name + ".t", 0.0, 86400.0));
      has_t = true;
    } else if (key == "duration") {
      LS_ASSIGN_OR_RETURN(c.duration_s, r.Number(v, name + ".duration", 0.0, 86400.0));
      has_duration = true;
    } else {
      return r.Unknown(KeyNode(node, key), name, key, "t, duration");
    }
    return Status::Ok();
  }));
  if (!has_t || !has_duration) return r.Error(node, name + ": a camera cover needs t and duration");
  sc.camera_covers.push_back(c);
  return Status::Ok();
}

Status ReadKidnap(const Reader& r, const YAML::Node& node, const std::string& name, Scenario& sc) {
  KidnapSpec k;
  bool has_t = false, has_pose = false;
  LS_RETURN_IF_ERROR(r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    if (key == "t") {
      LS_ASSIGN_OR_RETURN(k.t_s, r.Number(v, name + ".t", 0.0, 86400.0));
      has_t = true;
    } else if (key == "pose") {
      LS_ASSIGN_OR_RETURN(const auto p, r.Numbers(v, name + ".pose", 3, "a pose [x, y, yaw]"));
      k.pose = Pose2(p[0], p[1], p[2]);
      has_pose = true;
    } else if (key == "resume") {
      LS_ASSIGN_OR_RETURN(k.resume, r.Integer(v, name + ".resume", -1, 1000000));
    } else {
      return r.Unknown(KeyNode(node, key), name, key, "t, pose, resume");
    }
    return Status::Ok();
  }));
  if (!has_t || !has_pose) return r.Error(node, name + ": a kidnap needs t and pose");
  sc.kidnaps.push_back(k);
  return Status::Ok();
}

using ItemFn = Status (*)(const Reader&, const YAML::Node&, const std::string&, Scenario&);

Status ReadList(const Reader& r, const YAML::Node& node, const std::string& name, ItemFn fn, Scenario& sc) {
  if (node.IsNull()) return Status::Ok();
  if (!node.IsSequence()) return r.Error(node, name + ": expected a list");
  std::size_t i = 0;
  for (const auto& item : node) {
    LS_RETURN_IF_ERROR(fn(r, item, name + "[" + std::to_string(i) + "]", sc));
    ++i;
  }
  return Status::Ok();
}

// A flat section with some list-valued keys.
Status ReadSection(const Reader& r, const YAML::Node& node, ConfigView view,
                   const std::vector<std::pair<std::string, ItemFn>>& lists, Scenario& sc) {
  if (node.IsNull()) return Status::Ok();
  const std::string& name = view.section();
  return r.ForEachKey(node, name, [&](const std::string& key, const YAML::Node& v) -> Status {
    for (const auto& [list_key, fn] : lists) {
      if (key == list_key) return ReadList(r, v, name + "." + key, fn, sc);
    }
    if (!v.IsScalar()) {
      if (view.Find(key) == nullptr) return r.Error(KeyNode(node, key), "unknown key '" + name + "." + key + "'");
      return r.Error(v, name + "." + key + ": expected a single value");
    }
    Status s = view.SetFromText(key, v.Scalar());
    if (!s.ok()) return r.Error(view.Find(key) == nullptr ? KeyNode(node, key) : v, s.message());
    return Status::Ok();
  });
}

Expected<Scenario> Parse(std::string_view text, const std::string& file, int depth);

// `base: other.yaml` (relative to this file): the scenario starts as that
// one; this file's flat keys override it and each list it gives (walls,
// regions, waypoints, people, kidnaps, camera_covers) replaces the base's.
Expected<Scenario> BaseScenario(const Reader& r, const YAML::Node& root, const std::string& file, int depth) {
  const YAML::Node base = root["base"];
  if (!base) return Scenario{};
  if (!base.IsScalar()) return r.Error(base, "base: expected the path of a scenario file");
  if (depth >= 4) return r.Error(base, "base: scenarios nest more than 4 deep (a cycle?)");
  std::filesystem::path path(base.Scalar());
  if (path.is_relative()) path = std::filesystem::path(file).parent_path() / path;
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path.string(), kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(Scenario sc, Parse(text, path.string(), depth + 1));
  if (!sc.world.map.empty() && std::filesystem::path(sc.world.map).is_relative()) {
    sc.world.map = (path.parent_path() / sc.world.map).lexically_normal().string();
  }
  // The lists this file gives replace the base's.
  if (root["kidnaps"]) sc.kidnaps.clear();
  if (root["camera_covers"]) sc.camera_covers.clear();
  if (root["people"]) sc.people.clear();
  if (root["world"] && root["world"].IsMap() && root["world"]["walls"]) sc.walls.clear();
  if (root["world"] && root["world"].IsMap() && root["world"]["regions"]) sc.regions.clear();
  if (root["robot"] && root["robot"].IsMap() && root["robot"]["waypoints"]) sc.waypoints.clear();
  return sc;
}

Expected<Scenario> Parse(std::string_view text, const std::string& file, int depth) {
  const Reader r(file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) return ParseError(file, YamlLine(root), "expected a mapping of sections at the top level");
  LS_ASSIGN_OR_RETURN(Scenario sc, BaseScenario(r, root, file, depth));
  std::vector<ConfigView> views = sc.Views();
  auto view = [&](const char* s) -> ConfigView& {
    for (auto& v : views) {
      if (v.section() == s) return v;
    }
    return views.front();  // not reached: every section below has a view
  };
  LS_RETURN_IF_ERROR(r.ForEachKey(root, "scenario file", [&](const std::string& key, const YAML::Node& v) -> Status {
    if (key == "scenario" || key == "lidar" || key == "odometry" || key == "imu" || key == "camera") {
      return ReadSection(r, v, view(key.c_str()), {}, sc);
    }
    if (key == "world") return ReadSection(r, v, view("world"), {{"walls", ReadWall}, {"regions", ReadRegion}}, sc);
    if (key == "robot") return ReadSection(r, v, view("robot"), {{"waypoints", ReadWaypoint}}, sc);
    if (key == "people") return ReadList(r, v, "people", ReadPeopleGroup, sc);
    if (key == "kidnaps") return ReadList(r, v, "kidnaps", ReadKidnap, sc);
    if (key == "camera_covers") return ReadList(r, v, "camera_covers", ReadCameraCover, sc);
    if (key == "base") return Status::Ok();  // read first (BaseScenario)
    return r.Error(KeyNode(root, key), "unknown section '" + key +
                                           "' (expected base, scenario, world, robot, people, kidnaps, camera_covers, "
                                           "lidar, odometry, imu, camera)");
  }));
  Status s = sc.ValidateFields();
  if (!s.ok()) return ParseError(file, 0, s.message());
  return sc;
}

}  // namespace

Expected<Scenario> ParseScenarioYaml(std::string_view text, const std::string& file) {
  try {
    return Parse(text, file, 0);
  } catch (const std::exception& e) {  // yaml-cpp throws on some malformed node accesses
    return ParseError(file, 0, std::string("invalid scenario: ") + e.what());
  }
}

Expected<Scenario> LoadScenarioFile(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path, kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(Scenario sc, ParseScenarioYaml(text, path));
  if (!sc.world.map.empty() && std::filesystem::path(sc.world.map).is_relative()) {
    sc.world.map = (std::filesystem::path(path).parent_path() / sc.world.map).lexically_normal().string();
  }
  return sc;
}

}  // namespace locstudio
