// Project: field tables, checks, paths, saving. The reader is in
// project_yaml.cpp.

#include "engine/project/project.h"

#include <filesystem>
#include <set>
#include <sstream>

#include "engine/core/config_io.h"
#include "engine/core/file_util.h"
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
  return Status::Ok();
}

const FieldTable<ProjectMap>& ProjectMap::Fields() {
  static const auto table = FieldTable<ProjectMap>()
                                .String("file", &ProjectMap::file, "map_server YAML")
                                .String("build", &ProjectMap::build,
                                        "ground_truth: build the map from the log's ground truth (mapping section); "
                                        "world: the simulated world's grid (input.simulate only)");
  return table;
}

Status ProjectMap::Validate() const {
  if (!build.empty() && build != "ground_truth" && build != "world") {
    return InvalidArgument("build: expected ground_truth or world, got '" + build + "'");
  }
  if (!file.empty() && !build.empty()) return InvalidArgument("file: give one of map.file and map.build");
  return Status::Ok();
}

const FieldTable<ProjectGtPoints>& ProjectGtPoints::Fields() {
  static const auto table =
      FieldTable<ProjectGtPoints>()
          .String("file", &ProjectGtPoints::file, "ground-truth points CSV (name,stamp_s,x_m,y_m,yaw_deg)")
          .Double("every", &ProjectGtPoints::every_s, "s", 0, 1e6,
                  "sample a point from the ground truth every this many seconds (0 = off)")
          .Bool("heading", &ProjectGtPoints::heading, "sampled points carry the ground-truth heading");
  return table;
}

Status ProjectGtPoints::Validate() const {
  if (!file.empty() && every_s > 0) return InvalidArgument("every: give one of file and every");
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
          .Int("plot_height", &ReportOptions::plot_height_px, "px", 64, 8192, "height of each plot");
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

Status Project::Validate(const LocalizerRegistry& registry) const {
  LS_RETURN_IF_ERROR(ValidateConfig(input, "input"));
  LS_RETURN_IF_ERROR(ValidateConfig(map, "map"));
  LS_RETURN_IF_ERROR(ValidateConfig(mapping, "mapping"));
  LS_RETURN_IF_ERROR(ValidateConfig(gt_points, "ground_truth_points"));
  LS_RETURN_IF_ERROR(ValidateConfig(evaluation, "evaluate"));
  LS_RETURN_IF_ERROR(ValidateConfig(report, "report"));
  if (name.empty()) return InvalidArgument("name: must not be empty");
  if (map.build == "world" && input.simulate.empty()) {
    return InvalidArgument("map.build: world is the simulated world's grid; it needs input.simulate");
  }
  std::set<std::string> names;
  for (const auto& p : pipelines) {
    if (p.name.empty()) return InvalidArgument("pipelines: a pipeline has no name");
    if (p.name.find_first_of("/\\") != std::string::npos || p.name == "." || p.name == "..") {
      return InvalidArgument("pipelines." + p.name + ": a name may not contain '/' (it names an output folder)");
    }
    if (!names.insert(p.name).second) return InvalidArgument("pipelines: duplicate name '" + p.name + "'");
    const LocalizerEntry* entry = registry.Find(p.pipeline);
    if (entry == nullptr) {
      std::string known;
      for (const auto& n : registry.Names()) known += (known.empty() ? "" : ", ") + n;
      return InvalidArgument("pipelines." + p.name + ".pipeline: unknown pipeline '" + p.pipeline +
                             "' (known: " + known + ")");
    }
    if (entry->needs_map && map.file.empty() && map.build.empty()) {
      return InvalidArgument("pipelines." + p.name + ": pipeline '" + p.pipeline +
                             "' needs a map: give map.file or map.build: ground_truth");
    }
    auto factory = MakeConfiguredFactory(registry, p);
    if (!factory.ok()) return factory.status();
    if (p.init != "gt" && p.init != "global") {
      auto init = ParseInitialPose(p.init, Trajectory{}, "pipelines." + p.name + ".init");
      if (!init.ok()) return init.status();
    }
  }
  return Status::Ok();
}

std::string Project::Resolve(const std::string& path) const {
  if (path.empty() || base_dir.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

int Project::FindPipeline(const std::string& pipeline_name) const {
  for (std::size_t i = 0; i < pipelines.size(); ++i) {
    if (pipelines[i].name == pipeline_name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// A YAML scalar as text: quoted when plain YAML would read it differently.
std::string Scalar(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_of(":#{}[],&*!|>'\"%@`\n") == std::string::npos &&
                     s.front() != ' ' && s.back() != ' ' && s.front() != '-' && s != "~" && s != "null";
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

// One flat section, only the fields that differ from the defaults.
template <typename C>
void EmitSection(std::ostringstream& out, const std::string& section, C value, bool always = false) {
  C defaults;
  ConfigView view = Bind(section, value);
  ConfigView base = Bind(section, defaults);
  std::string body;
  for (std::size_t i = 0; i < view.fields().size(); ++i) {
    const std::string v = view.GetText(view.fields()[i]);
    if (!always && v == base.GetText(base.fields()[i])) continue;
    body += "  " + view.fields()[i].info->key + ": " + Scalar(v) + "\n";
  }
  if (!body.empty()) out << section << ":\n" << body;
}

std::string Rebase(const std::string& path, const std::string& from_dir, const std::string& to_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  const fs::path abs = fs::absolute(fs::path(from_dir.empty() ? "." : from_dir) / path).lexically_normal();
  return abs.lexically_relative(fs::absolute(to_dir.empty() ? "." : to_dir).lexically_normal()).string();
}

}  // namespace

std::string Project::ToYaml() const {
  std::ostringstream out;
  out << "schema_version: " << kSchemaVersion << "\n";
  out << "name: " << Scalar(name) << "\n";
  EmitSection(out, "input", input);
  if (!input.set.empty()) {
    if (out.str().rfind("input:\n") == std::string::npos) out << "input:\n";
    out << "  set:\n";
    for (const auto& s : input.set) out << "    - " << Scalar(s) << "\n";
  }
  EmitSection(out, "map", map);
  EmitSection(out, "mapping", mapping);
  EmitSection(out, "ground_truth_points", gt_points);
  {
    // evaluate: relative to the project default (align none), not the struct's.
    EvaluationConfig value = evaluation, defaults = DefaultEvaluation();
    ConfigView view = Bind("evaluate", value), base = Bind("evaluate", defaults);
    std::string body;
    for (std::size_t i = 0; i < view.fields().size(); ++i) {
      const std::string v = view.GetText(view.fields()[i]);
      if (v != base.GetText(base.fields()[i])) body += "  " + view.fields()[i].info->key + ": " + Scalar(v) + "\n";
    }
    if (!body.empty()) out << "evaluate:\n" << body;
  }
  EmitSection(out, "report", report);
  out << "pipelines:\n";
  if (pipelines.empty()) out.seekp(-1, std::ios_base::cur), out << " []\n";
  for (const auto& p : pipelines) {
    out << "  - name: " << Scalar(p.name) << "\n";
    out << "    pipeline: " << Scalar(p.pipeline) << "\n";
    out << "    seed: " << p.seed << "\n";
    out << "    init: " << Scalar(p.init) << "\n";
    if (p.params.empty()) continue;
    out << "    params:\n";
    std::vector<std::string> sections;
    for (const auto& s : p.params) {
      if (std::find(sections.begin(), sections.end(), s.section) == sections.end()) sections.push_back(s.section);
    }
    for (const auto& section : sections) {
      out << "      " << Scalar(section) << ":\n";
      for (const auto& s : p.params) {
        if (s.section == section) out << "        " << Scalar(s.key) << ": " << Scalar(s.value) << "\n";
      }
    }
  }
  return out.str();
}

Status Project::Save(const std::string& path) const {
  const std::string to_dir = fs::path(path).parent_path().string();
  Project copy = *this;
  const bool moved = fs::absolute(to_dir.empty() ? "." : to_dir).lexically_normal() !=
                     fs::absolute(base_dir.empty() ? "." : base_dir).lexically_normal();
  if (moved) {
    for (std::string* p : {&copy.input.log, &copy.input.simulate, &copy.map.file, &copy.gt_points.file}) {
      *p = Rebase(*p, base_dir, to_dir);
    }
  }
  return WriteFileAtomic(path, copy.ToYaml());
}

}  // namespace locstudio
