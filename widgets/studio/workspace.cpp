#include "widgets/studio/workspace.h"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "engine/core/config_io.h"
#include "engine/project/mask.h"
#include "engine/project/pipeline_run.h"
#include "engine/render/octomap_scene.h"
#include "engine/sim/scenario.h"
#include "maps/octomap_voxels.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;

std::string ProjectFileOf(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec) && fs::exists(fs::path(path) / "project.yaml", ec)) {
    return (fs::path(path) / "project.yaml").string();
  }
  return fs::path(path).filename() == "project.yaml" ? path : std::string();
}

bool UsesCamera(const Project& project, const LocalizerRegistry& registry) {
  return std::any_of(project.pipelines.begin(), project.pipelines.end(), [&](const PipelineSpec& spec) {
    const LocalizerEntry* entry = registry.Find(spec.pipeline);
    return entry != nullptr && entry->needs_camera;
  });
}

std::string Assignment(const std::string& key, double value) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);  // shortest round trip
  return key + "=" + (ec == std::errc() ? std::string(buf, end) : std::to_string(value));
}

// The interactive camera preview of a simulated project (see the header):
// 1 Hz at 320 x 240, the intrinsics scaled to match. No change when a
// pipeline uses the camera or the scenario has none.
Status PreviewCamera(const LocalizerRegistry& registry, Project* project) {
  if (project->input.simulate.empty() || UsesCamera(*project, registry)) return Status::Ok();
  LS_ASSIGN_OR_RETURN(Scenario scenario, LoadScenarioFile(project->Resolve(project->input.simulate)));
  std::vector<ConfigView> views = scenario.Views();
  for (const auto& set : project->input.set) LS_RETURN_IF_ERROR(ApplyOverride(set, views));
  const CameraSettings& c = scenario.camera;
  if (!c.enabled) return Status::Ok();
  const double sx = 320.0 / c.width, sy = 240.0 / c.height;
  auto& set = project->input.set;
  set.push_back(Assignment("camera.rate", std::min(c.rate_hz, 1.0)));
  set.push_back("camera.width=320");
  set.push_back("camera.height=240");
  set.push_back(Assignment("camera.fx", c.fx * sx));
  set.push_back(Assignment("camera.fy", c.fy * sy));
  if (c.cx >= 0) set.push_back(Assignment("camera.cx", c.cx * sx));
  if (c.cy >= 0) set.push_back(Assignment("camera.cy", c.cy * sy));
  return Status::Ok();
}

// The keyframe markers (the map's library, else the log's camera frames)
// and the OctoMap's voxels; a damaged OctoMap leaves the 3-D view empty
// and says why in octomap_problem.
void AdoptHybridMap(Workspace* ws) {
  const HybridMap* hm = ws->hybrid_map.get();
  ws->keyframes = hm != nullptr && !hm->keyframes.empty() ? LibraryKeyframes(hm->keyframes)
                                                          : SelectKeyframes(*ws->log, ws->ground_truth());
  if (hm == nullptr || !hm->octomap_bt) return;
  auto voxels = ReadOctomapVoxels(*hm->octomap_bt, ws->session->info().map_source + ": OctoMap");
  if (!voxels.ok()) {
    ws->octomap_problem = voxels.status().message();
    return;
  }
  OctomapViewOptions view;
  view.hide_ceiling = true;  // the rooms seen from above
  ws->octomap_voxels = OctomapRenderVoxels(*voxels, view);
}

// Opens `project` (as the studio runs it) and makes the workspace around it.
Expected<Workspace> OpenSession(Project project, std::shared_ptr<const LocalizerRegistry> registry,
                                const ProgressFn& progress, const CancelToken& cancel) {
  LS_RETURN_IF_ERROR(PreviewCamera(*registry, &project));
  SessionOptions options;
  options.read_mask = false;  // LoadStudioFiles reads it, a bad one being a warning
  LS_ASSIGN_OR_RETURN(auto opened, Session::Open(std::move(project), std::move(registry), options, progress, cancel));
  std::shared_ptr<const Session> session(std::move(opened));
  Workspace ws;
  ws.name = session->project().name;
  ws.session = session;
  ws.log = std::shared_ptr<const SensorLog>(session, &session->log());
  if (session->map()) ws.map = *session->map();
  ws.map_metadata.resolution_m = ws.map.resolution();
  ws.map_metadata.origin = ws.map.origin();
  ws.map_metadata.image = "map.pgm";
  ws.mask = EmptyMask(ws.map);
  // An .lsmap's own mask (the project has none of its own: Session::Open).
  if (session->info().mask_from_map && session->mask()) ws.mask = *session->mask();
  ws.gt_points = session->gt_points();
  ws.hybrid_map = session->hybrid_map();
  AdoptHybridMap(&ws);
  MarkSaved(&ws);
  return ws;
}

Expected<Workspace> OpenProjectFile(const std::string& file, std::shared_ptr<const LocalizerRegistry> registry,
                                    const ProgressFn& progress, const CancelToken& cancel) {
  LS_ASSIGN_OR_RETURN(Project project, Project::Load(file, *registry));
  LS_ASSIGN_OR_RETURN(Workspace ws, OpenSession(project, std::move(registry), progress, cancel));
  ws.source_path = file;
  ws.project_file = file;
  ws.map_path = project.map.file.empty() ? (fs::path(file).parent_path() / "map.yaml").string()
                                         : project.Resolve(project.map.file);
  if (!project.map.file.empty()) (void)ReadMapServerMap(ws.map_path, &ws.map_metadata);
  ws.project = std::make_shared<Project>(std::move(project));
  return ws;
}

// A preset folder (or its scenario.yaml) as a project: see the header.
Expected<Workspace> OpenPreset(const std::string& path, std::shared_ptr<const LocalizerRegistry> registry,
                               const ProgressFn& progress, const CancelToken& cancel) {
  std::error_code ec;
  const std::string scenario_path = fs::is_directory(path, ec) ? (fs::path(path) / "scenario.yaml").string() : path;
  if (!fs::exists(scenario_path, ec)) {
    return NotFound(scenario_path + ": no such file (expected a project, a preset folder or its scenario.yaml)");
  }
  ReportProgress(progress, 0.0, "reading scenario");
  LS_ASSIGN_OR_RETURN(Scenario scenario, LoadScenarioFile(scenario_path));
  const fs::path dir = fs::absolute(scenario_path).parent_path();
  Project project;
  project.name = scenario.settings.name.empty() ? dir.filename().string() : scenario.settings.name;
  project.base_dir = dir.string();
  project.input.simulate = fs::path(scenario_path).filename().string();
  const bool has_map = fs::exists(dir / "map.yaml", ec);
  if (has_map)
    project.map.file = "map.yaml";
  else
    project.map.build = "world";
  project.pipelines = DefaultPipelines(*registry);
  LS_ASSIGN_OR_RETURN(Workspace ws, OpenSession(std::move(project), std::move(registry), progress, cancel));
  ws.source_path = path;
  ws.map_path = (dir / "map.yaml").string();
  if (has_map) (void)ReadMapServerMap(ws.map_path, &ws.map_metadata);
  return ws;
}

}  // namespace

std::string StudioDir(const Workspace& ws) {
  if (!ws.project_file.empty()) return fs::path(ws.project_file).parent_path().string();
  if (ws.session && !ws.session->project().base_dir.empty()) return ws.session->project().base_dir;
  return fs::path(ws.map_path).parent_path().string();
}

std::string MaskPath(const Workspace& ws) {
  if (ws.project) return ws.project->MaskPath();
  return (fs::path(StudioDir(ws)) / kMaskFile).string();
}

std::string ParameterSetsPath(const Workspace& ws) { return (fs::path(StudioDir(ws)) / kParameterSetsFile).string(); }

void LoadStudioFiles(Workspace* ws, std::vector<std::string>* warnings) {
  std::error_code ec;
  const std::string mask_path = MaskPath(*ws);
  if (fs::exists(mask_path, ec)) {
    auto mask = ReadMask(mask_path, ws->map);
    if (mask.ok())
      ws->mask = ws->saved_mask = std::move(*mask);
    else
      warnings->push_back("mask not loaded: " + mask.status().message());
  }
  auto sets = ReadParameterSets(ParameterSetsPath(*ws), ws->pipelines(), ws->session->registry());
  if (sets.ok())
    ws->parameter_sets = std::move(*sets);
  else
    warnings->push_back("parameter sets not loaded: " + sets.status().message());
}

Status SaveMask(const Workspace& ws) {
  const std::string path = MaskPath(ws);
  std::error_code ec;
  if (MaskedCellCount(ws.mask) == 0 && !fs::exists(path, ec)) return Status::Ok();
  return WriteMask(path, ws.mask);
}

Expected<Workspace> OpenWorkspace(const std::string& path, std::shared_ptr<const LocalizerRegistry> registry,
                                  const ProgressFn& progress, const CancelToken& cancel) {
  if (const std::string file = ProjectFileOf(path); !file.empty()) {
    return OpenProjectFile(file, std::move(registry), progress, cancel);
  }
  return OpenPreset(path, std::move(registry), progress, cancel);
}

Expected<Workspace> OpenLogAndMap(const std::string& log_path, const std::string& map_yaml_path,
                                  std::shared_ptr<const LocalizerRegistry> registry, const ProgressFn& progress,
                                  const CancelToken& cancel) {
  Project project;
  project.name = fs::path(log_path).stem().string();
  if (project.name.empty()) project.name = "log";
  project.base_dir = fs::absolute(map_yaml_path).parent_path().string();
  project.input.log = fs::absolute(log_path).string();
  project.map.file = fs::absolute(map_yaml_path).string();
  project.pipelines = DefaultPipelines(*registry);
  LS_ASSIGN_OR_RETURN(Workspace ws, OpenSession(std::move(project), std::move(registry), progress, cancel));
  if (ws.log->empty()) return InvalidArgument(log_path + ": the log has no events");
  ws.source_path = log_path;
  ws.map_path = map_yaml_path;
  (void)ReadMapServerMap(map_yaml_path, &ws.map_metadata);
  return ws;
}

}  // namespace locstudio
