#include "widgets/studio/workspace.h"

#include <algorithm>
#include <filesystem>

#include "engine/io/format.h"
#include "engine/project/project.h"
#include "engine/project/session.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;

std::string ScenarioPathOf(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return (fs::path(path) / "scenario.yaml").string();
  const fs::path p(path);
  return path;
}

std::string ProjectFileOf(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec) && fs::exists(fs::path(path) / "project.yaml", ec)) {
    return (fs::path(path) / "project.yaml").string();
  }
  return fs::path(path).filename() == "project.yaml" ? path : std::string();
}

Expected<Workspace> OpenProjectFile(const std::string& file, const ProgressFn& progress, const CancelToken& cancel) {
  LS_ASSIGN_OR_RETURN(Project project, Project::Load(file));
  Project opened = project;
  if (!opened.input.simulate.empty()) {
    // Interactive preview of a simulated camera (see the header).
    for (const char* s : {"camera.rate=1", "camera.width=320", "camera.height=240", "camera.fx=262.5", "camera.fy=262.5"}) {
      opened.input.set.push_back(s);
    }
  }
  LS_ASSIGN_OR_RETURN(auto session, Session::Open(std::move(opened), progress, cancel));
  Workspace ws;
  ws.name = project.name;
  ws.source_path = file;
  ws.project_file = file;
  ws.map = *session->map();
  ws.map_metadata.resolution_m = ws.map.resolution();
  ws.map_metadata.origin = ws.map.origin();
  ws.map_path = project.map.file.empty() ? (fs::path(file).parent_path() / "map.yaml").string()
                                         : project.Resolve(project.map.file);
  if (!project.map.file.empty()) (void)ReadMapServerMap(ws.map_path, &ws.map_metadata);
  ws.gt_points = session->gt_points();
  ws.people = session->people();
  ws.ground_truth = session->ground_truth();
  ws.ground_truth.name = "ground truth";
  std::shared_ptr<const Session> shared(std::move(session));
  ws.log = std::shared_ptr<const SensorLog>(shared, &shared->log());
  ws.session = shared;
  ws.project = std::make_shared<Project>(std::move(project));
  ws.mask = OccupancyGrid(ws.map.width(), ws.map.height(), ws.map.resolution(), ws.map.origin(), OccupancyGrid::kFree);
  ws.keyframes = SelectKeyframes(*ws.log, ws.ground_truth);
  return ws;
}

bool AnyMasked(const OccupancyGrid& mask) {
  return std::any_of(mask.cells().begin(), mask.cells().end(), [](std::int8_t v) { return v >= 50; });
}

}  // namespace

std::string StudioDir(const Workspace& ws) {
  const std::string& anchor = !ws.project_file.empty() ? ws.project_file : ws.map_path;
  return fs::path(anchor).parent_path().string();
}

std::string MaskPath(const Workspace& ws) { return (fs::path(StudioDir(ws)) / "mask.yaml").string(); }

std::string ParameterSetsPath(const Workspace& ws) { return (fs::path(StudioDir(ws)) / kParameterSetsFile).string(); }

void LoadStudioFiles(Workspace* ws, std::vector<std::string>* warnings) {
  std::error_code ec;
  const std::string mask_path = MaskPath(*ws);
  if (fs::exists(mask_path, ec)) {
    auto mask = ReadMapServerMap(mask_path);
    if (!mask.ok()) {
      warnings->push_back("mask not loaded: " + mask.status().message());
    } else if (mask->width() != ws->map.width() || mask->height() != ws->map.height()) {
      warnings->push_back(mask_path + ": mask not loaded: it is " + std::to_string(mask->width()) + " x " +
                          std::to_string(mask->height()) + " cells, the map " + std::to_string(ws->map.width()) +
                          " x " + std::to_string(ws->map.height()));
    } else {
      // Only masked / not masked matters (unknown in the PGM is not masked).
      auto& cells = ws->mask.mutable_cells();
      for (std::size_t i = 0; i < cells.size(); ++i) {
        cells[i] = mask->cells()[i] >= 50 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
      }
    }
  }
  auto sets = ReadParameterSets(ParameterSetsPath(*ws));
  if (sets.ok()) ws->parameter_sets = std::move(*sets);
  else warnings->push_back("parameter sets not loaded: " + sets.status().message());
}

Status SaveMask(const Workspace& ws) {
  const std::string path = MaskPath(ws);
  std::error_code ec;
  if (!AnyMasked(ws.mask) && !fs::exists(path, ec)) return Status::Ok();
  MapServerMetadata meta;
  meta.image = "mask.pgm";
  meta.resolution_m = ws.mask.resolution();
  meta.origin = ws.mask.origin();
  return WriteMapServerMap(path, ws.mask, meta);
}

Status SaveProjectFile(Workspace& ws, const std::string& map_yaml, const std::string& gt_csv) {
  if (!ws.project) return Status::Ok();
  const fs::path dir = fs::path(ws.project_file).parent_path();
  auto relative = [&](const std::string& p) {
    std::error_code ec;
    const fs::path r = fs::relative(p, dir, ec);
    return ec || r.empty() ? p : r.string();
  };
  if (!map_yaml.empty()) {
    ws.project->map.file = relative(map_yaml);
    ws.project->map.build.clear();
  }
  if (!gt_csv.empty()) {
    ws.project->gt_points.file = relative(gt_csv);
    ws.project->gt_points.every_s = 0.0;
  }
  return ws.project->Save(ws.project_file);
}

Expected<Workspace> OpenWorkspace(const std::string& path, const ProgressFn& progress, const CancelToken& cancel) {
  if (const std::string file = ProjectFileOf(path); !file.empty()) return OpenProjectFile(file, progress, cancel);
  const std::string scenario_path = ScenarioPathOf(path);
  std::error_code ec;
  if (!fs::exists(scenario_path, ec)) return NotFound(scenario_path + ": no such file (expected a preset folder or its scenario.yaml)");
  ReportProgress(progress, 0.0, "reading scenario");
  LS_ASSIGN_OR_RETURN(Scenario scenario, LoadScenarioFile(scenario_path));
  const fs::path dir = fs::path(scenario_path).parent_path();
  Workspace ws;
  ws.name = scenario.settings.name;
  ws.source_path = path;
  ws.map_path = (dir / "map.yaml").string();

  std::optional<OccupancyGrid> world_map;
  if (!scenario.world.map.empty()) {
    LS_ASSIGN_OR_RETURN(OccupancyGrid g, ReadMapServerMap(scenario.world.map));
    world_map = std::move(g);
  }
  if (scenario.camera.enabled) {  // interactive preview of the camera (see the header)
    scenario.camera.rate_hz = std::min(scenario.camera.rate_hz, 1.0);
    scenario.camera.fx *= 320.0 / scenario.camera.width;
    scenario.camera.fy *= 240.0 / scenario.camera.height;
    scenario.camera.width = 320;
    scenario.camera.height = 240;
  }
  ReportProgress(progress, 0.1, "simulating log");
  auto sim = Simulate(scenario, world_map ? &*world_map : nullptr,
                      [&](double f, std::string_view stage) { ReportProgress(progress, 0.1 + 0.8 * f, stage); },
                      &cancel);
  if (!sim.ok()) return sim.status();
  if (fs::exists(ws.map_path, ec)) {
    LS_ASSIGN_OR_RETURN(ws.map, ReadMapServerMap(ws.map_path, &ws.map_metadata));
  } else {
    ws.map = std::move(sim->world_grid);
    ws.map_metadata.resolution_m = ws.map.resolution();
    ws.map_metadata.origin = ws.map.origin();
    ws.map_metadata.image = "map.pgm";
  }
  ws.people = std::move(sim->people);
  ws.log = std::make_shared<const SensorLog>(std::move(sim->log));
  ws.ground_truth = GroundTruthTrajectory(*ws.log);
  ws.ground_truth.name = "ground truth";
  ws.mask = OccupancyGrid(ws.map.width(), ws.map.height(), ws.map.resolution(), ws.map.origin(), OccupancyGrid::kFree);
  ws.keyframes = SelectKeyframes(*ws.log, ws.ground_truth);
  ReportProgress(progress, 1.0, "done");
  return ws;
}

Expected<Workspace> OpenLogAndMap(const std::string& log_path, const std::string& map_yaml_path) {
  Workspace ws;
  LS_ASSIGN_OR_RETURN(ws.map, ReadMapServerMap(map_yaml_path, &ws.map_metadata));
  LS_ASSIGN_OR_RETURN(SensorLog log, LoadSensorLog(log_path));
  if (log.empty()) return InvalidArgument(log_path + ": the log has no events");
  ws.name = fs::path(log_path).stem().string();
  ws.source_path = log_path;
  ws.map_path = map_yaml_path;
  ws.log = std::make_shared<const SensorLog>(std::move(log));
  ws.ground_truth = GroundTruthTrajectory(*ws.log);
  ws.ground_truth.name = "ground truth";
  ws.mask = OccupancyGrid(ws.map.width(), ws.map.height(), ws.map.resolution(), ws.map.origin(), OccupancyGrid::kFree);
  ws.keyframes = SelectKeyframes(*ws.log, ws.ground_truth);
  return ws;
}

OccupancyGrid MaskedMap(const OccupancyGrid& map, const OccupancyGrid& mask) {
  OccupancyGrid out = map;
  if (mask.width() != map.width() || mask.height() != map.height()) return out;
  auto& cells = out.mutable_cells();
  const auto& m = mask.cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (m[i] >= 50) cells[i] = OccupancyGrid::kUnknown;
  }
  return out;
}

}  // namespace locstudio
