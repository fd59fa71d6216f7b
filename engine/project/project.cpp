// Project: field tables, checks, paths, saving. The reader is in
// project_yaml.cpp.

#include "engine/project/project.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <set>

#include "engine/core/config_io.h"
#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/core/yaml_emit.h"
#include "engine/project/mask.h"
#include "engine/project/pipeline_run.h"

namespace locstudio {

namespace fs = std::filesystem;

const FieldTable<ProjectInput>& ProjectInput::Fields() {
  static const auto table =
      FieldTable<ProjectInput>()
          .String("log", &ProjectInput::log, "log file or folder (CARMEN, TUM RGB-D folder, locstudio dataset)")
          .String("simulate", &ProjectInput::simulate, "scenario YAML to simulate instead of a log")
          .Int("seed", &ProjectInput::seed, "", -1, 2147483647, "simulation seed; -1 = the scenario's");
  return table;
}

Status ProjectInput::Validate() const {
  if (log.empty() == simulate.empty()) return InvalidArgument("log: give exactly one of input.log and input.simulate");
  if (!log.empty() && (seed >= 0 || !set.empty())) {
    return InvalidArgument("seed: input.seed and input.set apply to input.simulate only");
  }
  for (const auto& [key, path] : {std::pair{"log", &log}, std::pair{"simulate", &simulate}}) {
    std::string unset;
    ExpandEnvPath(*path, &unset);
    if (!unset.empty()) {
      return InvalidArgument(std::string(key) + ": ${" + unset +
                             "} is not set in the environment (set it, or write ${" + unset + ":-DEFAULT})");
    }
  }
  return Status::Ok();
}

const FieldTable<ProjectMap>& ProjectMap::Fields() {
  static const auto table = FieldTable<ProjectMap>()
                                .String("file", &ProjectMap::file, "map_server YAML, or an .lsmap hybrid map")
                                .String("file_sha256", &ProjectMap::file_sha256,
                                        "SHA-256 of the map YAML this project was saved with (checked on load)")
                                .String("mask", &ProjectMap::mask,
                                        "ignore-for-localization mask YAML (default: mask.yaml beside the project)")
                                .String("mask_sha256", &ProjectMap::mask_sha256,
                                        "SHA-256 of the mask YAML this project was saved with (checked on load)")
                                .String("build", &ProjectMap::build,
                                        "ground_truth: build the map from the log's ground truth (mapping section); "
                                        "slam: build it over the poses SLAM estimates from the log; "
                                        "world: the simulated world's grid (input.simulate only)")
                                .String("keyframes", &ProjectMap::keyframes,
                                        "tour: a keyframe library from a mapping tour of the simulated world "
                                        "(input.simulate only; the keyframes section); empty: none")
                                .Int("tour_seed", &ProjectMap::tour_seed, "", -1, 2147483647,
                                     "the mapping tour's scenario seed; -1 = the run's scenario seed + 1000")
                                .Double("tour_camera_rate", &ProjectMap::tour_camera_rate_hz, "Hz", 0.1, 100.0,
                                        "camera rate of the mapping tour");
  return table;
}

Status ProjectMap::Validate() const {
  if (!build.empty() && build != "ground_truth" && build != "slam" && build != "world") {
    return InvalidArgument("build: expected ground_truth, slam or world, got '" + build + "'");
  }
  if (!file.empty() && !build.empty()) return InvalidArgument("file: give one of map.file and map.build");
  if (!keyframes.empty() && keyframes != "tour") {
    return InvalidArgument("keyframes: expected tour or nothing, got '" + keyframes + "'");
  }
  if (!file_sha256.empty() && file.empty()) return InvalidArgument("file_sha256: map.file_sha256 needs map.file");
  if (!mask_sha256.empty() && mask.empty()) return InvalidArgument("mask_sha256: map.mask_sha256 needs map.mask");
  return Status::Ok();
}

const FieldTable<ProjectGtPoints>& ProjectGtPoints::Fields() {
  static const auto table =
      FieldTable<ProjectGtPoints>()
          .String("file", &ProjectGtPoints::file, "ground-truth points CSV (name,stamp_s,x_m,y_m,yaw_deg)")
          .String("file_sha256", &ProjectGtPoints::file_sha256,
                  "SHA-256 of the CSV this project was saved with (checked on load)")
          .Double("every", &ProjectGtPoints::every_s, "s", 0, 1e6,
                  "sample a point from the ground truth every this many seconds (0 = off)")
          .Bool("heading", &ProjectGtPoints::heading, "sampled points carry the ground-truth heading");
  return table;
}

Status ProjectGtPoints::Validate() const {
  if (!file.empty() && every_s > 0) return InvalidArgument("every: give one of file and every");
  if (!file_sha256.empty() && file.empty()) return InvalidArgument("file_sha256: needs ground_truth_points.file");
  return Status::Ok();
}

const FieldTable<ReportOptions>& ReportOptions::Fields() {
  static const auto table =
      FieldTable<ReportOptions>()
          .String("title", &ReportOptions::title, "report title (empty: the project name)")
          .Bool("embed_images", &ReportOptions::embed_images, "inline the images in index.html as well")
          .Int("map_width", &ReportOptions::map_width_px, "px", 64, 8192, "width of the map render")
          .Int("map_height", &ReportOptions::map_height_px, "px", 64, 8192, "height of the map render")
          .Int("plot_width", &ReportOptions::plot_width_px, "px", 64, 8192, "width of each plot")
          .Int("plot_height", &ReportOptions::plot_height_px, "px", 64, 8192, "height of each plot")
          .Bool("layers", &ReportOptions::layers, "render the error heat map and the map-change layer")
          .Nested("error_map", &ReportOptions::error_map)
          .Nested("map_change", &ReportOptions::map_change);
  return table;
}

Status ReportOptions::Validate() const { return Status::Ok(); }

void PipelineSpec::Set(const std::string& section, const std::string& key, const std::string& value) {
  for (auto& p : params) {
    if (p.section == section && p.key == key) {
      p.value = value;
      return;
    }
  }
  params.push_back({section, key, value, 0});
}

EvaluationConfig Project::DefaultEvaluation() {
  EvaluationConfig c;
  c.align = "none";
  return c;
}

namespace {

// Project::Validate's checks. `file` empty: plain messages; else each
// failure is a parse error at the line of the entry at fault.
class ProjectChecker {
 public:
  ProjectChecker(const Project& project, const LocalizerRegistry& registry, const std::string& file)
      : p_(project), registry_(registry), file_(file) {}

  Status Run() const {
    const ProjectLines& at = p_.lines;
    LS_RETURN_IF_ERROR(At(at.input, ValidateConfig(p_.input, "input")));
    LS_RETURN_IF_ERROR(At(at.map, ValidateConfig(p_.map, "map")));
    LS_RETURN_IF_ERROR(At(at.mapping, ValidateConfig(p_.mapping, "mapping")));
    LS_RETURN_IF_ERROR(At(at.gt_points, ValidateConfig(p_.gt_points, "ground_truth_points")));
    LS_RETURN_IF_ERROR(At(at.evaluate, ValidateConfig(p_.evaluation, "evaluate")));
    LS_RETURN_IF_ERROR(At(at.lost_track, ValidateConfig(p_.lost_track, "lost_track")));
    LS_RETURN_IF_ERROR(At(at.report, ValidateConfig(p_.report, "report")));
    if (p_.name.empty()) return At(at.name, InvalidArgument("name: must not be empty"));
    if (p_.map.build == "world" && p_.input.simulate.empty()) {
      return At(at.map, InvalidArgument("map.build: world is the simulated world's grid; it needs input.simulate"));
    }
    if (p_.map.keyframes == "tour" && p_.input.simulate.empty()) {
      return At(at.map, InvalidArgument("map.keyframes: tour simulates a mapping tour of the scenario; it needs "
                                        "input.simulate (for a recorded log, give map.file an .lsmap with a "
                                        "keyframe library)"));
    }
    if (p_.map.keyframes == "tour" && p_.map.file.empty() && p_.map.build.empty()) {
      return At(at.map, InvalidArgument("map.keyframes: tour puts the keyframes in the map's frame; it needs "
                                        "map.file or map.build"));
    }
    if (p_.map.keyframes == "tour") LS_RETURN_IF_ERROR(At(at.keyframes, ValidateConfig(p_.keyframes, "keyframes")));
    const LocalizerRegistry& registry = registry_;
    std::set<std::string> names;
    for (const auto& p : p_.pipelines) {
      if (!names.insert(p.name).second) {
        return At(p.line, InvalidArgument("pipelines: duplicate name '" + p.name + "'"));
      }
      LS_RETURN_IF_ERROR(At(p.line, Pipeline(registry, p)));
      // Parameters against the pipeline's field tables, at their own lines.
      auto factory = MakeConfiguredFactory(registry, p, file_);
      if (!factory.ok()) {
        const bool placed = file_.empty() || factory.status().message().rfind(file_ + ":", 0) == 0;
        return placed ? factory.status() : At(p.line, factory.status());
      }
    }
    return Status::Ok();
  }

 private:
  Status At(long line, const Status& s) const {
    if (s.ok() || file_.empty()) return s;
    return ParseError(file_, line, s.message());
  }

  Status Pipeline(const LocalizerRegistry& registry, const PipelineSpec& p) const {
    if (p.name.empty()) return InvalidArgument("pipelines: a pipeline has no name");
    if (p.name.find_first_of("/\\") != std::string::npos || p.name == "." || p.name == "..") {
      return InvalidArgument("pipelines." + p.name + ": a name may not contain '/' (it names an output folder)");
    }
    const LocalizerEntry* entry = registry.Find(p.pipeline);
    if (entry == nullptr) {
      std::string known;
      for (const auto& n : registry.Names()) known += (known.empty() ? "" : ", ") + n;
      return InvalidArgument("pipelines." + p.name + ".pipeline: unknown pipeline '" + p.pipeline +
                             "' (known: " + known + ")");
    }
    if (entry->needs_map && p_.map.file.empty() && p_.map.build.empty()) {
      return InvalidArgument("pipelines." + p.name + ": pipeline '" + p.pipeline +
                             "' needs a map: give map.file or map.build: ground_truth");
    }
    if (p.init != "gt" && p.init != "global") {
      auto init = ParseInitialPose(p.init, Trajectory{}, "pipelines." + p.name + ".init");
      if (!init.ok()) return init.status();
    }
    return Status::Ok();
  }

  const Project& p_;
  const LocalizerRegistry& registry_;
  std::string file_;
};

}  // namespace

Status Project::Validate(const LocalizerRegistry& registry, const std::string& file) const {
  return ProjectChecker(*this, registry, file).Run();
}

std::string Project::Resolve(const std::string& written) const {
  const std::string path = ExpandEnvPath(written);
  if (path.empty() || base_dir.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

std::string Project::MaskPath() const { return Resolve(map.mask.empty() ? std::string(kMaskFile) : map.mask); }

Status Project::VerifyParts(const std::string& file) const {
  struct Part {
    const char* key;
    const std::string& path;
    const std::string& sha;
    long line;
  };
  const Part parts[] = {{"map.file", map.file, map.file_sha256, lines.map_file_sha256},
                        {"map.mask", map.mask, map.mask_sha256, lines.map_mask_sha256},
                        {"ground_truth_points.file", gt_points.file, gt_points.file_sha256, lines.gt_file_sha256}};
  for (const Part& part : parts) {
    if (part.sha.empty() || part.path.empty()) continue;
    const std::string what = std::string(part.key) + " '" + part.path + "'";
    auto bytes = ReadFileToString(Resolve(part.path));
    if (!bytes.ok()) {
      return ParseError(file, part.line,
                        what + " is missing (" + bytes.status().message() +
                            "): the project was saved with it; restore it or save the project again");
    }
    if (Sha256Hex(*bytes) != part.sha) {
      return ParseError(file, part.line,
                        what +
                            " is not the file this project was saved with (its SHA-256 differs): a mixed "
                            "project, a part of one save beside the project file of another (an interrupted "
                            "save, or a file replaced by hand); restore the files of one save, or remove the "
                            "hash to accept the file as it is");
    }
  }
  return Status::Ok();
}

int Project::FindPipeline(const std::string& pipeline_name) const {
  for (std::size_t i = 0; i < pipelines.size(); ++i) {
    if (pipelines[i].name == pipeline_name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// One flat section, only the fields that differ from `defaults`, then what
// `extra` writes (keys the field table does not hold).
template <typename C>
void EmitSection(YAML::Emitter& out, const std::string& section, C value, C defaults = C(),
                 const std::function<void(YAML::Emitter&)>& extra = nullptr) {
  ConfigView view = Bind(section, value);
  ConfigView base = Bind(section, defaults);
  std::vector<std::pair<std::string, std::string>> changed;
  for (std::size_t i = 0; i < view.fields().size(); ++i) {
    const std::string v = view.GetText(view.fields()[i]);
    if (v != base.GetText(base.fields()[i])) changed.emplace_back(view.fields()[i].info->key, v);
  }
  if (changed.empty() && !extra) return;
  out << YAML::Key << section << YAML::Value << YAML::BeginMap;
  for (const auto& [key, v] : changed) out << YAML::Key << key << YAML::Value << v;
  if (extra) extra(out);
  out << YAML::EndMap;
}

void EmitPipeline(YAML::Emitter& out, const PipelineSpec& p) {
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << p.name;
  out << YAML::Key << "pipeline" << YAML::Value << p.pipeline;
  out << YAML::Key << "seed" << YAML::Value << std::to_string(p.seed);
  out << YAML::Key << "init" << YAML::Value << p.init;
  if (!p.params.empty()) {
    std::vector<std::string> sections;
    for (const auto& s : p.params) {
      if (std::find(sections.begin(), sections.end(), s.section) == sections.end()) sections.push_back(s.section);
    }
    out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
    for (const auto& section : sections) {
      out << YAML::Key << section << YAML::Value << YAML::BeginMap;
      for (const auto& s : p.params) {
        if (s.section == section) out << YAML::Key << s.key << YAML::Value << s.value;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

// A path with ${NAME} in it is kept as written: it names a place per
// machine, not one beside the project.
std::string Rebase(const std::string& path, const std::string& from_dir, const std::string& to_dir) {
  if (path.empty() || fs::path(path).is_absolute() || path.find("${") != std::string::npos) return path;
  const fs::path abs = fs::absolute(fs::path(from_dir.empty() ? "." : from_dir) / path).lexically_normal();
  return abs.lexically_relative(fs::absolute(to_dir.empty() ? "." : to_dir).lexically_normal()).string();
}

}  // namespace

std::string Project::ToYaml() const {
  YAML::Emitter out;
  ConfigureYamlEmitter(out);
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kSchemaVersion;
  out << YAML::Key << "name" << YAML::Value << name;
  std::function<void(YAML::Emitter&)> input_set;
  if (!input.set.empty()) {
    input_set = [&](YAML::Emitter& o) {
      o << YAML::Key << "set" << YAML::Value << YAML::BeginSeq;
      for (const auto& s : input.set) o << s;
      o << YAML::EndSeq;
    };
  }
  EmitSection(out, "input", input, ProjectInput(), input_set);
  EmitSection(out, "map", map);
  EmitSection(out, "mapping", mapping);
  EmitSection(out, "slam", slam);
  EmitSection(out, "keyframes", keyframes);
  EmitSection(out, "ground_truth_points", gt_points);
  EmitSection(out, "evaluate", evaluation, DefaultEvaluation());  // relative to the project default (align none)
  EmitSection(out, "lost_track", lost_track);
  EmitSection(out, "report", report);
  out << YAML::Key << "pipelines" << YAML::Value;
  if (pipelines.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const auto& p : pipelines) EmitPipeline(out, p);
  out << YAML::EndSeq << YAML::EndMap;
  return YamlText(out);
}

Status Project::Save(const std::string& path) const {
  const std::string to_dir = fs::path(path).parent_path().string();
  Project copy = *this;
  const bool moved = fs::absolute(to_dir.empty() ? "." : to_dir).lexically_normal() !=
                     fs::absolute(base_dir.empty() ? "." : base_dir).lexically_normal();
  if (moved) {
    for (std::string* p :
         {&copy.input.log, &copy.input.simulate, &copy.map.file, &copy.map.mask, &copy.gt_points.file}) {
      *p = Rebase(*p, base_dir, to_dir);
    }
  }
  return WriteFileAtomic(path, copy.ToYaml());
}

}  // namespace locstudio
