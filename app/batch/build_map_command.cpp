// locstudio-batch build-map: an occupancy grid from a log and known poses,
// written as a map_server map (.yaml) or, with the log's keyframe library
// and OctoMap, as a hybrid map (.lsmap, maps/hybrid_map.h). With --poses slam
// the poses are estimated from the log's scans and raw odometry first
// (engine/mapping/slam/slam.h) and written beside the map as MAP.slam.tum.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/io/map_server.h"
#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/io/trajectory_io.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/mapping/octomap_builder.h"
#include "engine/mapping/slam/slam.h"
#include "engine/vision/keyframe_builder.h"
#include "maps/lsmap_file.h"

namespace locstudio::batch {

namespace {

struct BuildMapArgs {
  std::string log_path;
  std::string poses = "gt";
  std::string out;
  std::string config_path;
  std::vector<std::string> sets;
  std::string keyframes;   // "on", "off"; empty: on when the log has a camera (.lsmap only)
  std::string octomap;     // "on", "off"; empty: on when the log has a camera (.lsmap only)
  std::string octomap_bt;  // also write the OctoMap to this .bt file
};

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

struct BuildMapConfig {
  GridMapperConfig mapping;
  KeyframeBuilderConfig keyframes;
  OctomapConfig octomap;
  SlamConfig slam;  // --poses slam

  std::vector<ConfigView> Views() {
    return {Bind("mapping", mapping), Bind("keyframes", keyframes), Bind("octomap", octomap), Bind("slam", slam)};
  }
  // What the map's provenance records: the slam section (last) only when it was used.
  std::vector<ConfigView> UsedViews(bool with_slam) {
    std::vector<ConfigView> views = Views();
    if (!with_slam) views.pop_back();
    return views;
  }
};

Status LoadConfig(const BuildMapArgs& a, BuildMapConfig* config) {
  std::vector<ConfigView> views = config->Views();
  if (!a.config_path.empty()) {
    LS_RETURN_IF_ERROR(LoadConfigYamlFile(a.config_path, views, /*allow_unknown_sections=*/true));
  }
  for (const auto& set : a.sets) LS_RETURN_IF_ERROR(ApplyOverride(set, views));
  LS_RETURN_IF_ERROR(ValidateConfig(config->mapping, "mapping"));
  LS_RETURN_IF_ERROR(ValidateConfig(config->octomap, "octomap"));
  LS_RETURN_IF_ERROR(ValidateConfig(config->slam, "slam"));
  return ValidateConfig(config->keyframes, "keyframes");
}

// MAP.yaml / MAP.lsmap -> MAP.slam.tum.
std::string SlamTrajectoryPath(const std::string& out) {
  return std::filesystem::path(out).replace_extension(".slam.tum").string();
}

// --poses slam: runs the SLAM, prints its figures, writes MAP.slam.tum and
// returns its text in *tum_text (for the .lsmap provenance).
Expected<Trajectory> RunSlamPoses(const BuildMapArgs& a, const LogSource& log, const SlamConfig& config,
                                  std::string* tum_text) {
  ProgressBar bar("SLAM");
  auto slam = RunSlam(log, config, bar.Callback());
  bar.Finish();
  if (!slam.ok()) return slam.status();
  const SlamResult& r = *slam;
  std::printf(
      "slam: %zu scans, %zu submaps, %zu loop closures (of %zu searches), %zu optimizations in %.2f s; "
      "front end %.1f s, loop search %.1f s; total %.1f s for %.0f s of log (%.0fx real time)\n",
      r.scans, r.submaps, r.loop_closures, r.loop_attempts, r.optimizations, r.optimization_s, r.front_end_s,
      r.loop_closure_s, r.total_s, r.log_duration_s, r.total_s > 0.0 ? r.log_duration_s / r.total_s : 0.0);
  const std::string path = SlamTrajectoryPath(a.out);
  LS_RETURN_IF_ERROR(WriteTumTrajectory(path, r.trajectory));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) return IoError(path + ": cannot read back the SLAM trajectory just written");
  *tum_text = text.str();
  std::printf("wrote %s (%zu poses)\n", path.c_str(), r.trajectory.size());
  return std::move(slam->trajectory);
}

Expected<Trajectory> LoadPoses(const BuildMapArgs& a, const LogSource& log) {
  if (a.poses != "gt" && a.poses != "log") return LoadTrajectory(a.poses);
  // A CARMEN log's corrected poses are its ground truth.
  LS_ASSIGN_OR_RETURN(Trajectory poses, GroundTruthTrajectory(log));
  if (poses.empty()) return NotFound(a.log_path + ": the log has no ground-truth (corrected) poses");
  return poses;
}

void PrintGrid(const std::string& out, const GridMapResult& r) {
  const auto c = r.grid.Count();
  std::printf("wrote %s: %d x %d cells at %.3f m (%zu scans used, %zu skipped; free %zu, occupied %zu, unknown %zu)\n",
              out.c_str(), r.grid.width(), r.grid.height(), r.grid.resolution(), r.scans_used, r.scans_skipped, c.free,
              c.occupied, c.unknown);
}

// The keyframe library, when asked for and the log has a camera; an empty
// one otherwise (the message says why).
Expected<std::vector<Keyframe>> BuildKeyframes(const BuildMapArgs& a, const LogSource& log, const Trajectory& poses,
                                               const KeyframeBuilderConfig& config) {
  if (a.keyframes == "off") {
    std::printf("keyframes: off\n");
    return std::vector<Keyframe>{};
  }
  if (!log.info().has_camera) {
    if (a.keyframes == "on") return InvalidArgument(a.log_path + ": --keyframes on, but the log has no camera");
    std::printf("keyframes: none (the log has no camera)\n");
    return std::vector<Keyframe>{};
  }
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar("keyframes");
  auto result = BuildKeyframeLibrary(log, poses, config, bar.Callback());
  bar.Finish();
  if (!result.ok()) return result.status();
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  std::printf("keyframes: %zu of %zu camera frames (%zu without a pose, %zu blind), %zu 3-D points, in %.1f s\n",
              result->keyframes.size(), result->frames, result->frames_without_pose, result->frames_blind,
              result->points, took.count());
  return std::move(result->keyframes);
}

// The OctoMap (engine/mapping/octomap_builder.h), when asked for and the
// log has a camera: from the keyframes' depth images (octomap.source
// keyframes, when there are keyframes) or the log's camera frames; nullopt
// otherwise (the message says why). With --octomap-bt, also written there.
Expected<std::optional<std::string>> BuildOctomapLayer(const BuildMapArgs& a, const LogSource& log,
                                                       const Trajectory& poses, const OctomapConfig& config,
                                                       const std::vector<Keyframe>& keyframes) {
  if (a.octomap == "off") {
    std::printf("octomap: off\n");
    return std::optional<std::string>();
  }
  if (!log.info().has_camera) {
    if (a.octomap == "on" || !a.octomap_bt.empty()) {
      return InvalidArgument(a.log_path + ": --octomap " + (a.octomap == "on" ? "on" : "-bt") +
                             ", but the log has no camera");
    }
    std::printf("octomap: none (the log has no camera)\n");
    return std::optional<std::string>();
  }
  const bool from_keyframes = config.source == "keyframes" && !keyframes.empty();
  if (config.source == "keyframes" && keyframes.empty()) {
    std::printf("octomap: no keyframes, inserting the log's camera frames instead\n");
  }
  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar("octomap");
  auto result = from_keyframes ? BuildOctomap(keyframes, config, bar.Callback())
                               : BuildOctomap(log, poses, config, bar.Callback());
  bar.Finish();
  if (!result.ok()) return result.status();
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  std::printf(
      "octomap: %zu occupied voxels (%.1f m^3) and %zu free at %.3f m, from %zu depth images of the %s (%zu points, "
      "%zu after the voxel filter), %zu bytes, in %.1f s\n",
      result->occupied_leaves, result->occupied_volume_m3, result->free_leaves, result->resolution_m, result->images,
      from_keyframes ? "keyframes" : "log", result->points, result->points_inserted, result->bt.size(), took.count());
  if (!a.octomap_bt.empty()) {
    LS_RETURN_IF_ERROR(WriteFileAtomic(a.octomap_bt, result->bt));
    std::printf("wrote %s\n", a.octomap_bt.c_str());
  }
  return std::optional<std::string>(std::move(result->bt));
}

Status WriteHybridMap(const BuildMapArgs& a, const LogSource& log, const Trajectory& poses, BuildMapConfig& config,
                      OccupancyGrid grid, std::string slam_tum) {
  HybridMap map;
  LS_ASSIGN_OR_RETURN(map.keyframes, BuildKeyframes(a, log, poses, config.keyframes));
  LS_ASSIGN_OR_RETURN(map.octomap_bt, BuildOctomapLayer(a, log, poses, config.octomap, map.keyframes));
  map.grids.emplace(kLocalizationGrid, std::move(grid));
  map.provenance.source_log_path = a.log_path;
  LS_ASSIGN_OR_RETURN(map.provenance.source_log_sha256, Sha256OfPath(a.log_path));
  map.provenance.parameters =
      "poses: " + a.poses + "\n" + ConfigToYaml(config.UsedViews(a.poses == "slam"), /*with_comments=*/false);
  map.provenance.slam_trajectory_tum = std::move(slam_tum);
  map.provenance.program_version = std::string("locstudio-batch ") + LOCSTUDIO_VERSION;
  ProgressBar bar("writing");
  Status s = WriteLsmap(a.out, map, bar.Callback());
  bar.Finish();
  return s;
}

int RunBuildMap(const BuildMapArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  BuildMapConfig config;
  if (Status s = LoadConfig(a, &config); !s.ok()) return Fail(s);
  const bool lsmap = EndsWith(a.out, ".lsmap");
  if (!a.keyframes.empty() && !lsmap) return Fail(InvalidArgument("--keyframes needs an .lsmap output"));
  if ((!a.octomap.empty() || !a.octomap_bt.empty()) && !lsmap) {
    return Fail(InvalidArgument("--octomap and --octomap-bt need an .lsmap output"));
  }
  if (!a.octomap_bt.empty() && a.octomap == "off") return Fail(InvalidArgument("--octomap-bt with --octomap off"));
  // A dataset is streamed (twice: the extent, then the scans), not held.
  auto log = OpenLogSource(a.log_path);
  if (!log.ok()) return Fail(log.status());
  std::string slam_tum;
  auto poses = a.poses == "slam" ? RunSlamPoses(a, **log, config.slam, &slam_tum) : LoadPoses(a, **log);
  if (!poses.ok()) return Fail(poses.status());
  ProgressBar bar("mapping");
  auto result = BuildGridMap(**log, *poses, config.mapping, bar.Callback());
  bar.Finish();
  if (!result.ok()) return Fail(result.status());
  if (lsmap) {
    if (Status s = WriteHybridMap(a, **log, *poses, config, result->grid, std::move(slam_tum)); !s.ok()) return Fail(s);
    PrintGrid(a.out, *result);
  } else {
    MapServerMetadata meta;
    meta.occupied_thresh = config.mapping.occupied_thresh;
    meta.free_thresh = config.mapping.free_thresh;
    if (Status s = WriteMapServerMap(a.out, result->grid, meta); !s.ok()) return Fail(s);
    PrintGrid(a.out, *result);
  }
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  std::printf("build-map: %.1f s\n", took.count());
  return kExitOk;
}

}  // namespace

void RegisterBuildMap(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<BuildMapArgs>();
  CLI::App* cmd = app.add_subcommand(
      "build-map",
      "Build an occupancy grid (log-odds with ray tracing) from a log's laser scans at known poses, and "
      "write it as a ROS map_server YAML + PGM, or (--out MAP.lsmap) as a hybrid map with the keyframe library of "
      "the log's camera frames and the OctoMap of their depth images.");
  cmd->add_option("log", args->log_path, "log with laser scans (CARMEN, locstudio dataset)")->required();
  cmd->add_option("--poses", args->poses,
                  "where the scan poses come from: gt or log (the log's ground truth / corrected poses), slam "
                  "(estimated from the scans and raw odometry; written as MAP.slam.tum), or a trajectory file")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output map: MAP.yaml (the PGM is written beside it) or MAP.lsmap")->required();
  cmd->add_option("--keyframes", args->keyframes,
                  "with an .lsmap output: build the keyframe library (default: on when the log has a camera)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--octomap", args->octomap,
                  "with an .lsmap output: build the OctoMap from the camera's depth images (default: on when the log "
                  "has a camera)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--octomap-bt", args->octomap_bt, "with an .lsmap output: also write the OctoMap as this .bt file");
  cmd->add_option("--config", args->config_path,
                  "YAML file with 'mapping', 'keyframes', 'octomap' and 'slam' sections");
  cmd->add_option("--set", args->sets,
                  "override a parameter, e.g. --set mapping.resolution=0.1 --set keyframes.min_distance=1 --set "
                  "octomap.resolution=0.1");
  cmd->callback([args, exit_code] { *exit_code = RunBuildMap(*args); });
}

}  // namespace locstudio::batch
