// locstudio-batch build-map: an occupancy grid from a log and known poses.

#include <CLI/CLI.hpp>

#include <cstdio>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/io/map_server.h"
#include "engine/mapping/grid_mapper.h"

namespace locstudio::batch {

namespace {

struct BuildMapArgs {
  std::string log_path;
  std::string poses = "gt";
  std::string out;
  std::string config_path;
  std::vector<std::string> sets;
};

int RunBuildMap(const BuildMapArgs& a) {
  GridMapperConfig config;
  std::vector<ConfigView> views{Bind("mapping", config)};
  if (!a.config_path.empty()) {
    if (Status s = LoadConfigYamlFile(a.config_path, views, /*allow_unknown_sections=*/true); !s.ok()) return Fail(s);
  }
  for (const auto& set : a.sets) {
    if (Status s = ApplyOverride(set, views); !s.ok()) return Fail(s);
  }
  if (Status s = ValidateConfig(config, "mapping"); !s.ok()) return Fail(s);
  // A dataset is streamed (twice: the extent, then the scans), not held.
  auto log = OpenLogSource(a.log_path);
  if (!log.ok()) return Fail(log.status());
  Trajectory poses;
  if (a.poses == "gt" || a.poses == "log") {
    // A CARMEN log's corrected poses are its ground truth.
    auto gt = GroundTruthTrajectory(**log);
    if (!gt.ok()) return Fail(gt.status());
    poses = std::move(*gt);
    if (poses.empty()) return Fail(NotFound(a.log_path + ": the log has no ground-truth (corrected) poses"));
  } else {
    auto t = LoadTrajectory(a.poses);
    if (!t.ok()) return Fail(t.status());
    poses = std::move(*t);
  }
  ProgressBar bar("mapping");
  auto result = BuildGridMap(**log, poses, config, bar.Callback());
  bar.Finish();
  if (!result.ok()) return Fail(result.status());
  MapServerMetadata meta;
  meta.occupied_thresh = config.occupied_thresh;
  meta.free_thresh = config.free_thresh;
  if (Status s = WriteMapServerMap(a.out, result->grid, meta); !s.ok()) return Fail(s);
  const auto c = result->grid.Count();
  std::printf("wrote %s: %d x %d cells at %.3f m (%zu scans used, %zu skipped; free %zu, occupied %zu, unknown %zu)\n",
              a.out.c_str(), result->grid.width(), result->grid.height(), result->grid.resolution(), result->scans_used,
              result->scans_skipped, c.free, c.occupied, c.unknown);
  return kExitOk;
}

}  // namespace

void RegisterBuildMap(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<BuildMapArgs>();
  CLI::App* cmd = app.add_subcommand(
      "build-map",
      "Build an occupancy grid (log-odds with ray tracing) from a log's laser scans at known poses, and "
      "write it as a ROS map_server YAML + PGM.");
  cmd->add_option("log", args->log_path, "log with laser scans (CARMEN, locstudio dataset)")->required();
  cmd->add_option("--poses", args->poses,
                  "where the scan poses come from: gt or log (the log's ground truth / corrected poses), or a "
                  "trajectory file")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output map YAML (the PGM is written beside it)")->required();
  cmd->add_option("--config", args->config_path, "YAML file with a 'mapping' section");
  cmd->add_option("--set", args->sets, "override a parameter, e.g. --set mapping.resolution=0.1");
  cmd->callback([args, exit_code] { *exit_code = RunBuildMap(*args); });
}

}  // namespace locstudio::batch
