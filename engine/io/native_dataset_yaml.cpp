#include "engine/io/native_dataset_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>

#include "engine/core/parse.h"
#include "engine/core/yaml_emit.h"
#include "engine/core/yaml_keys.h"
#include "engine/io/csv_row.h"

namespace locstudio {

namespace {

constexpr const char* kFormatName = "locstudio-dataset";
constexpr std::size_t kMaxYamlBytes = 16u << 20;
constexpr int kMaxNesting = 32;
constexpr std::size_t kMaxDistortion = 14;  // OpenCV's longest model
constexpr int kMaxImageSide = 1 << 16;

// A flow list of numbers, each in its shortest exact form.
void EmitNumbers(YAML::Emitter& out, const std::vector<double>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << FormatShortest(v);
  out << YAML::EndSeq;
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  if (node.IsMap()) return "a mapping";
  return QuoteForMessage(node.Scalar());
}

// Bracket nesting, roughly (quotes ignored): yaml-cpp recurses per level.
int Nesting(const std::string& text) {
  int depth = 0, deepest = 0;
  for (char c : text) {
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if ((c == ']' || c == '}') && depth > 0) --depth;
  }
  return deepest;
}

class Parser {
 public:
  explicit Parser(const std::string& file) : file_(file) {}

  Status Error(const YAML::Node& node, const std::string& what) const {
    return ParseError(file_, YamlLine(node), what);
  }

  Status Expect(const YAML::Node& node, const std::string& key, const std::string& what) const {
    return Error(node, "expected " + what + " for '" + key + "', got " + Describe(node));
  }

  Status String(const YAML::Node& node, const std::string& key, std::string* out) const {
    if (!node.IsScalar()) return Expect(node, key, "a string");
    *out = node.Scalar();
    return Status::Ok();
  }

  Status Number(const YAML::Node& node, const std::string& key, double* out) const {
    const auto v = node.IsScalar() ? ParseDouble(node.Scalar()) : std::nullopt;
    if (!v) return Expect(node, key, "a finite number");
    *out = *v;
    return Status::Ok();
  }

  Status Int(const YAML::Node& node, const std::string& key, long long min, long long max, long long* out) const {
    const auto v = node.IsScalar() ? ParseInt(node.Scalar()) : std::nullopt;
    if (!v || *v < min || *v > max) {
      return Expect(node, key, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    *out = *v;
    return Status::Ok();
  }

  Status Numbers(const YAML::Node& node, const std::string& key, std::size_t min_n, std::size_t max_n,
                 std::vector<double>* out) const {
    const std::string what = min_n == max_n ? "a list of " + std::to_string(min_n) + " numbers"
                                            : "a list of at most " + std::to_string(max_n) + " numbers";
    if (!node.IsSequence() || node.size() < min_n || node.size() > max_n) return Expect(node, key, what);
    out->clear();
    for (const auto& item : node) {
      double v = 0.0;
      LS_RETURN_IF_ERROR(Number(item, key, &v));
      out->push_back(v);
    }
    return Status::Ok();
  }

  // Calls fn(key, value) for each entry of the mapping `node`
  // (ForEachYamlKey: repeated keys are errors); keys outside `allowed`
  // (when given) are errors too. `where` is empty for the top level.
  Status ForEach(const YAML::Node& node, const std::string& where, const std::vector<std::string>& allowed,
                 const std::function<Status(const std::string&, const YAML::Node&)>& fn) const {
    if (!node.IsMap()) return Expect(node, where.empty() ? "dataset.yaml" : where, "a mapping");
    return ForEachYamlKey(node, file_, where, [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string known;
        for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
        return Error(k, "unknown key " + QuoteForMessage(key) + (where.empty() ? "" : " in '" + where + "'") +
                            " (expected one of: " + known + ")");
      }
      return fn(key, v);
    });
  }

  Status Pose2Map(const YAML::Node& node, const std::string& where, Pose2* out) const {
    double v[3] = {0.0, 0.0, 0.0};
    LS_RETURN_IF_ERROR(ForEach(node, where, {"x_m", "y_m", "yaw_rad"}, [&](const std::string& k, const YAML::Node& n) {
      return Number(n, where + "." + k, &v[k == "x_m" ? 0 : k == "y_m" ? 1 : 2]);
    }));
    *out = Pose2(v[0], v[1], v[2]);
    return Status::Ok();
  }

  Status Pose3Map(const YAML::Node& node, const std::string& where, Pose3* out) const {
    std::vector<double> t = {0.0, 0.0, 0.0}, q = {0.0, 0.0, 0.0, 1.0};
    LS_RETURN_IF_ERROR(
        ForEach(node, where, {"translation_m", "rotation_xyzw"}, [&](const std::string& k, const YAML::Node& n) {
          return k == "translation_m" ? Numbers(n, where + "." + k, 3, 3, &t) : Numbers(n, where + "." + k, 4, 4, &q);
        }));
    const Eigen::Quaterniond rot(q[3], q[0], q[1], q[2]);
    if (!(rot.norm() > 1e-9) || !std::isfinite(rot.norm())) {
      return Error(node, "expected a non-zero quaternion for '" + where + ".rotation_xyzw'");
    }
    *out = Pose3(rot, Eigen::Vector3d(t[0], t[1], t[2]));
    return Status::Ok();
  }

  Status Camera(const YAML::Node& node, CameraInfo* cam) const {
    return ForEach(node, "sensors.camera", {"width", "height", "fx", "fy", "cx", "cy", "distortion", "depth_scale"},
                   [&](const std::string& k, const YAML::Node& n) -> Status {
                     const std::string key = "sensors.camera." + k;
                     long long side = 0;
                     if (k == "width" || k == "height") {
                       LS_RETURN_IF_ERROR(Int(n, key, 1, kMaxImageSide, &side));
                       (k == "width" ? cam->width : cam->height) = static_cast<int>(side);
                       return Status::Ok();
                     }
                     if (k == "distortion") return Numbers(n, key, 0, kMaxDistortion, &cam->distortion);
                     double* target = k == "fx"   ? &cam->fx
                                      : k == "fy" ? &cam->fy
                                      : k == "cx" ? &cam->cx
                                      : k == "cy" ? &cam->cy
                                                  : &cam->depth_scale;
                     return Number(n, key, target);
                   });
  }

  Status Lasers(const YAML::Node& node, std::vector<NativeDatasetHeader::Laser>* lasers) const {
    return ForEach(node, "sensors.lasers", {}, [&](const std::string& name, const YAML::Node& n) -> Status {
      if (!IsValidSensorName(name)) {
        return Error(n, "expected a laser name of letters, digits, '_', '-', '.', got " + QuoteForMessage(name));
      }
      NativeDatasetHeader::Laser laser{name, Pose2(), YamlLine(n)};
      LS_RETURN_IF_ERROR(
          ForEach(n, "sensors.lasers." + name, {"T_base_laser"}, [&](const std::string&, const YAML::Node& p) {
            return Pose2Map(p, "sensors.lasers." + name + ".T_base_laser", &laser.T_base_laser);
          }));
      lasers->push_back(std::move(laser));
      return Status::Ok();
    });
  }

  Status ExtrinsicsList(const YAML::Node& node, std::vector<Extrinsics>* out) const {
    if (!node.IsSequence()) return Expect(node, "sensors.extrinsics", "a list");
    for (const auto& item : node) {
      Extrinsics e;
      bool has_sensor = false;
      LS_RETURN_IF_ERROR(ForEach(item, "sensors.extrinsics[]", {"sensor", "T_base_sensor"},
                                 [&](const std::string& k, const YAML::Node& n) {
                                   if (k == "sensor") {
                                     has_sensor = true;
                                     return String(n, "sensors.extrinsics[].sensor", &e.sensor);
                                   }
                                   return Pose3Map(n, "sensors.extrinsics[].T_base_sensor", &e.T_base_sensor);
                                 }));
      if (!has_sensor) return Error(item, "expected a 'sensor' name in this extrinsics entry");
      out->push_back(std::move(e));
    }
    return Status::Ok();
  }

  Expected<NativeDatasetHeader> Root(const YAML::Node& root) const {
    NativeDatasetHeader h;
    bool has_format = false, has_version = false;
    const auto entry = [&](const std::string& k, const YAML::Node& n) -> Status {
      if (k == "format") {
        has_format = true;
        if (!n.IsScalar() || n.Scalar() != kFormatName) return Expect(n, k, std::string("'") + kFormatName + "'");
        return Status::Ok();
      }
      if (k == "schema_version") {
        has_version = true;
        long long v = 0;
        LS_RETURN_IF_ERROR(Int(n, k, 1, 1'000'000, &v));
        if (v > NativeDatasetHeader::kSchemaVersion) {
          return Unsupported(file_ + ":" + std::to_string(YamlLine(n)) + ": schema_version " + std::to_string(v) +
                             " is newer than this build reads (" + std::to_string(NativeDatasetHeader::kSchemaVersion) +
                             ")");
        }
        return Status::Ok();
      }
      if (k == "name") return String(n, k, &h.name);
      if (k == "params") {
        return ForEach(n, "params", {}, [&](const std::string& key, const YAML::Node& v) {
          return String(v, "params." + key, &h.params[key]);
        });
      }
      return ForEach(n, "sensors", {"lasers", "camera", "extrinsics"},
                     [&](const std::string& s, const YAML::Node& v) -> Status {
                       if (s == "lasers") return Lasers(v, &h.lasers);
                       if (s == "camera") {
                         h.has_camera = true;
                         return Camera(v, &h.camera);
                       }
                       return ExtrinsicsList(v, &h.extrinsics);
                     });
    };
    LS_RETURN_IF_ERROR(ForEach(root, "", {"format", "schema_version", "name", "sensors", "params"}, entry));
    if (!has_format) return ParseError(file_, 1, std::string("expected 'format: ") + kFormatName + "'");
    if (!has_version) return ParseError(file_, 1, "expected 'schema_version: 1'");
    return h;
  }

 private:
  const std::string& file_;
};

}  // namespace

bool IsValidSensorName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name.front() == '.') return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

namespace {

void EmitCamera(YAML::Emitter& out, const CameraInfo& c) {
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "width" << YAML::Value << c.width << YAML::Key << "height" << YAML::Value << c.height;
  for (const auto& [key, v] : {std::pair{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}}) {
    out << YAML::Key << key << YAML::Value << FormatShortest(v);
  }
  out << YAML::Key << "distortion" << YAML::Value;
  EmitNumbers(out, c.distortion);
  out << YAML::Comment("k1 k2 p1 p2 k3");
  out << YAML::Key << "depth_scale" << YAML::Value << FormatShortest(c.depth_scale)
      << YAML::Comment("raw depth units per metre");
  out << YAML::EndMap;
}

void EmitSensors(YAML::Emitter& out, const NativeDatasetHeader& h) {
  out << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "lasers" << YAML::Value;
  if (h.lasers.empty()) out << YAML::Flow;
  out << YAML::BeginMap;
  for (const auto& l : h.lasers) {
    out << YAML::Key << l.sensor << YAML::Value << YAML::BeginMap << YAML::Key << "T_base_laser" << YAML::Value;
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "x_m" << YAML::Value << FormatShortest(l.T_base_laser.x())
        << YAML::Key << "y_m" << YAML::Value << FormatShortest(l.T_base_laser.y()) << YAML::Key << "yaw_rad"
        << YAML::Value << FormatShortest(l.T_base_laser.yaw()) << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (h.has_camera) EmitCamera(out, h.camera);
  out << YAML::Key << "extrinsics" << YAML::Value;
  if (h.extrinsics.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const auto& e : h.extrinsics) {
    const auto& q = e.T_base_sensor.rotation();
    const auto& t = e.T_base_sensor.translation();
    out << YAML::BeginMap << YAML::Key << "sensor" << YAML::Value << e.sensor;
    out << YAML::Key << "T_base_sensor" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "translation_m" << YAML::Value;
    EmitNumbers(out, {t.x(), t.y(), t.z()});
    out << YAML::Key << "rotation_xyzw" << YAML::Value;
    EmitNumbers(out, {q.x(), q.y(), q.z(), q.w()});
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

}  // namespace

std::string NativeDatasetYaml(const NativeDatasetHeader& h) {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << YAML::Comment("locstudio native dataset; the format is described in docs/formats.md") << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatName;
  out << YAML::Key << "schema_version" << YAML::Value << NativeDatasetHeader::kSchemaVersion;
  out << YAML::Key << "name" << YAML::Value << h.name;
  EmitSensors(out, h);
  out << YAML::Key << "params" << YAML::Value;
  if (h.params.empty()) out << YAML::Flow;
  out << YAML::BeginMap;
  for (const auto& [k, v] : h.params) out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap << YAML::EndMap;
  return YamlText(out);
}

Expected<NativeDatasetHeader> ParseNativeDatasetYaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxYamlBytes)
    return ParseError(file, 0, "expected at most 16 MiB of YAML, got " + std::to_string(text.size()) + " bytes");
  if (Nesting(text) > kMaxNesting)
    return ParseError(file, 0, "expected at most " + std::to_string(kMaxNesting) + " nested brackets");
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull())
      return ParseError(file, 1, "expected a dataset description, got an empty file");
    return Parser(file).Root(root);
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  } catch (const std::exception& e) {
    return ParseError(file, 0, std::string("invalid YAML: ") + e.what());
  }
}

}  // namespace locstudio
