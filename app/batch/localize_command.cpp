// locstudio-batch localize: run a localization pipeline over a log.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/core/config_io.h"
#include "engine/core/parse.h"
#include "engine/eval/eval_report.h"
#include "engine/eval/evaluation.h"
#include "engine/io/format.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/map_server.h"
#include "engine/io/trajectory_io.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "engine/project/pipeline_run.h"

namespace locstudio::batch {

namespace {

struct LocalizeArgs {
  std::string log_path;
  std::string map_path;
  bool map_from_gt = false;
  std::string pipeline;
  std::string init;
  std::string params_path;
  std::vector<std::string> sets;
  std::string gt_points_path;
  std::string out_dir;
  int seed = 1;
};

int RunLocalize(const LocalizeArgs& a) {
  const LocalizerRegistry registry = MakeDefaultRegistry();
  // The parameters: defaults, the file's sections, then the --set overrides.
  auto factory = registry.MakeFactory(a.pipeline);
  if (!factory.ok()) return Fail(factory.status());
  std::vector<ConfigView> views = (*factory)->Parameters();
  if (!a.params_path.empty()) {
    // A params file may hold several pipelines' sections; only ours apply.
    if (Status s = LoadConfigYamlFile(a.params_path, views, /*allow_unknown_sections=*/true); !s.ok()) return Fail(s);
  }
  for (const auto& set : a.sets) {
    if (Status s = ApplyOverride(set, views); !s.ok()) return Fail(s);
  }
  auto log = LoadSensorLog(a.log_path);
  if (!log.ok()) return Fail(log.status());
  const Trajectory gt = GroundTruthTrajectory(*log);

  std::shared_ptr<const OccupancyGrid> map;
  if (!a.map_path.empty()) {
    auto grid = ReadMapServerMap(a.map_path);
    if (!grid.ok()) return Fail(grid.status());
    map = std::make_shared<const OccupancyGrid>(std::move(*grid));
  } else if (a.map_from_gt) {
    if (gt.empty()) return Fail(InvalidArgument("--map-from-gt: the log has no ground truth"));
    auto built = BuildGridMap(*log, gt, GridMapperConfig{});
    if (!built.ok()) return Fail(built.status());
    map = std::make_shared<const OccupancyGrid>(std::move(built->grid));
  } else if (registry.Find(a.pipeline)->needs_map) {
    return Fail(InvalidArgument("pipeline '" + a.pipeline + "' needs a map: give --map MAP.yaml or --map-from-gt"));
  }
  // Validate --init before the run, with the option's name in the message.
  if (auto init = ParseInitialPose(a.init, gt, "--init"); !init.ok()) return Fail(init.status());
  PipelineSpec spec;
  spec.name = a.pipeline;
  spec.pipeline = a.pipeline;
  spec.seed = static_cast<std::uint64_t>(a.seed);
  spec.init = a.init;
  for (const auto& view : views) {
    for (const auto& field : view.fields()) spec.params.push_back({view.section(), field.info->key, view.GetText(field), 0});
  }
  std::vector<GroundTruthPoint> points;
  if (!a.gt_points_path.empty()) {
    auto p = ReadGtPointsCsv(a.gt_points_path);
    if (!p.ok()) return Fail(p.status());
    points = std::move(*p);
  }
  RunInputs inputs;  // evaluation: localization in the map frame, no alignment
  inputs.log = &*log;
  inputs.map = map;
  inputs.ground_truth = &gt;
  inputs.gt_points = &points;

  ProgressBar bar(a.pipeline);
  auto result = RunPipelineOnLog(registry, spec, inputs, bar.Callback());
  bar.Finish();
  if (!result.ok()) return Fail(result.status());
  const RunResult* run = &result->run;

  if (Status s = EnsureOutputDir(a.out_dir); !s.ok()) return Fail(s);
  const std::string dir = a.out_dir + "/";
  if (Status s = WriteTumTrajectory(dir + "trajectory.tum", run->trajectory); !s.ok()) return Fail(s);
  if (Status s = WriteOutput(a.out_dir, "diagnostics.csv", DiagnosticsCsv(run->diagnostics)); !s.ok()) return Fail(s);
  if (Status s = WriteOutput(a.out_dir, "params.yaml", ConfigToYaml(views, true)); !s.ok()) return Fail(s);
  const RunTimings& t = run->timings;
  nlohmann::ordered_json info{{"pipeline", a.pipeline},
                              {"log", a.log_path},
                              {"map", a.map_path.empty() ? (a.map_from_gt ? "built from ground truth" : "") : a.map_path},
                              {"seed", a.seed},
                              {"init", InitialPoseText(result->initial)},
                              {"poses", run->trajectory.size()},
                              {"timings",
                               {{"wall_s", t.total_s},
                                {"cpu_s", t.cpu_s},
                                {"updates", t.updates},
                                {"update_median_ms", t.update_median_ms},
                                {"update_p95_ms", t.update_p95_ms},
                                {"log_duration_s", t.log_duration_s},
                                {"real_time_factor", t.real_time_factor}}}};
  if (Status s = WriteOutput(a.out_dir, "run.json", info.dump(2) + "\n"); !s.ok()) return Fail(s);
  std::printf("%s: %zu poses, %zu updates, median update %.3f ms, %.2f s CPU (%.0fx real time)\n", a.pipeline.c_str(),
              run->trajectory.size(), t.updates, t.update_median_ms, t.cpu_s, t.real_time_factor);

  if (!result->evaluation_error.empty()) return Fail(InvalidArgument("evaluation: " + result->evaluation_error));
  if (result->evaluation) {
    const EvaluationResult& eval = *result->evaluation;
    if (Status s = WriteOutput(a.out_dir, "metrics.json", ToJson(eval)); !s.ok()) return Fail(s);
    if (Status s = WriteOutput(a.out_dir, "metrics.md", ToMarkdownTable(eval)); !s.ok()) return Fail(s);
    std::printf("ATE (no alignment): rmse %.4f m over %zu poses\n", eval.ate.translation_m.rmse, eval.ate.pairs);
  }
  std::printf("wrote %strajectory.tum, diagnostics.csv, run.json\n", dir.c_str());
  return kExitOk;
}

}  // namespace

void RegisterLocalize(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "localize", "Run a localization pipeline over a log (on a map) and write its trajectory (TUM), per-scan "
                  "diagnostics (CSV) and, when the log has ground truth, metrics.json.");
  cmd->add_option("log", args->log_path, "log (CARMEN, TUM RGB-D folder, locstudio dataset)")->required();
  cmd->add_option("--pipeline", args->pipeline, "mcl, amcl, emcl2 or lidar_odom")->required();
  cmd->add_option("--map", args->map_path, "map_server YAML");
  cmd->add_flag("--map-from-gt", args->map_from_gt, "build the map from the log's ground truth first");
  cmd->add_option("--init", args->init, "gt (first ground-truth pose; the default when there is one), global, or "
                                        "x,y,yaw");
  cmd->add_option("--params", args->params_path, "YAML with the pipeline's parameter sections");
  cmd->add_option("--set", args->sets, "override a parameter, e.g. --set amcl.max_particles=3000");
  cmd->add_option("--gt-points", args->gt_points_path, "ground-truth points CSV to evaluate at");
  cmd->add_option("--seed", args->seed, "random seed of the run")->capture_default_str();
  cmd->add_option("--out", args->out_dir, "output folder")->required();
  cmd->callback([args, exit_code] { *exit_code = RunLocalize(*args); });
}

}  // namespace locstudio::batch
