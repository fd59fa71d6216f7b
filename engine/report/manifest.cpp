// Input hashes and run keys of a report.

#include "engine/report/manifest.h"

#include <cstring>
#include <filesystem>

#include "engine/core/config_io.h"
#include "engine/io/map_server.h"
#include "engine/core/sha256.h"
#include "engine/sim/scenario.h"
#include "git_id.h"  // LOCSTUDIO_GIT_ID, written at build time (cmake/LocstudioGitId.cmake)

#ifndef LOCSTUDIO_VERSION
#define LOCSTUDIO_VERSION "unknown"
#endif
#ifndef LOCSTUDIO_GIT_ID
#define LOCSTUDIO_GIT_ID ""
#endif

namespace locstudio {

namespace {

namespace fs = std::filesystem;

Status AddInput(Manifest& m, const std::string& role, const std::string& path) {
  LS_ASSIGN_OR_RETURN(std::string hash, Sha256OfPath(path));
  m.inputs.push_back({role, path, std::move(hash)});
  return Status::Ok();
}

std::string GridHash(const OccupancyGrid& grid) {
  std::string bytes;
  auto put = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const int w = grid.width(), h = grid.height();
  const double r = grid.resolution(), x = grid.origin().x(), y = grid.origin().y(), yaw = grid.origin().yaw();
  put(&w, sizeof w), put(&h, sizeof h), put(&r, sizeof r), put(&x, sizeof x), put(&y, sizeof y), put(&yaw, sizeof yaw);
  put(grid.cells().data(), grid.cells().size());
  return Sha256Hex(bytes);
}

}  // namespace

std::string ProgramVersion() { return LOCSTUDIO_VERSION; }
std::string GitBuildId() { return LOCSTUDIO_GIT_ID; }

Expected<Manifest> BuildManifest(const std::string& project_path, const Session& session) {
  const Project& p = session.project();
  Manifest m;
  m.program_version = ProgramVersion();
  m.git_id = GitBuildId();
  if (!project_path.empty()) LS_RETURN_IF_ERROR(AddInput(m, "project", project_path));
  std::string key = "locstudio report inputs v1\n" + m.program_version + "\n" + m.git_id + "\n";
  if (!p.input.simulate.empty()) {
    const std::string scenario_path = p.Resolve(p.input.simulate);
    LS_RETURN_IF_ERROR(AddInput(m, "scenario", scenario_path));
    LS_ASSIGN_OR_RETURN(Scenario scenario, LoadScenarioFile(scenario_path));
    if (!scenario.world.map.empty()) {
      LS_RETURN_IF_ERROR(AddInput(m, "scenario map", scenario.world.map));
    }
    key += "simulate " + m.inputs.back().sha256 + " seed " + std::to_string(p.input.seed) + "\n";
    for (const auto& s : p.input.set) key += "set " + s + "\n";
  } else {
    LS_RETURN_IF_ERROR(AddInput(m, "log", p.Resolve(p.input.log)));
    key += "log " + m.inputs.back().sha256 + "\n";
  }
  if (!p.map.file.empty()) {
    const std::string yaml = p.Resolve(p.map.file);
    LS_RETURN_IF_ERROR(AddInput(m, "map", yaml));
    MapServerMetadata meta;
    if (ReadMapServerMap(yaml, &meta).ok() && !meta.image.empty()) {
      const fs::path image =
          fs::path(meta.image).is_absolute() ? fs::path(meta.image) : fs::path(yaml).parent_path() / meta.image;
      LS_RETURN_IF_ERROR(AddInput(m, "map image", image.string()));
    }
  }
  if (!p.gt_points.file.empty()) LS_RETURN_IF_ERROR(AddInput(m, "gt points", p.Resolve(p.gt_points.file)));
  if (!session.info().mask_source.empty()) {
    LS_RETURN_IF_ERROR(AddInput(m, "mask", session.info().mask_source));
    MapServerMetadata meta;
    if (ReadMapServerMap(session.info().mask_source, &meta).ok() && !meta.image.empty()) {
      LS_RETURN_IF_ERROR(
          AddInput(m, "mask image", (fs::path(session.info().mask_source).parent_path() / meta.image).string()));
    }
  }
  if (session.run_map()) {  // the map the runs use: with the mask applied
    m.map_cells_sha256 = GridHash(*session.run_map());
    key += "map " + m.map_cells_sha256 + "\n";
  }
  if (p.map.keyframes == "tour") {  // the keyframe library the runs retrieve from
    KeyframeBuilderConfig keyframes = p.keyframes;
    key += "keyframes tour seed " + std::to_string(p.map.tour_seed) + " rate " +
           std::to_string(p.map.tour_camera_rate_hz) + "\n" +
           ConfigToYaml({Bind("keyframes", keyframes)}, /*with_comments=*/false);
  }
  m.inputs_key = Sha256Hex(key);
  for (const auto& spec : p.pipelines) {
    LS_ASSIGN_OR_RETURN(std::string run_key, RunKey(session, m.inputs_key, spec));
    m.run_keys.push_back(std::move(run_key));
  }
  return m;
}

Expected<std::string> RunKey(const Session& session, const std::string& inputs_key, const PipelineSpec& spec) {
  LS_ASSIGN_OR_RETURN(auto factory, MakeConfiguredFactory(session.registry(), spec));
  const RunOptions options = session.Inputs().run_options;
  const std::string text =
      "locstudio run v1\n" + inputs_key + "\n" + spec.pipeline + "\nseed " + std::to_string(spec.seed) + "\ninit " +
      spec.init + "\nsnapshots " + std::to_string(options.particle_snapshot_every) + " " +
      std::to_string(options.particle_snapshot_max) + "\n" + ConfigToYaml(factory->Parameters(), false);
  return Sha256Hex(text);
}

}  // namespace locstudio
