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
#include "engine/io/nav2_params.h"
#include "engine/io/trajectory_io.h"
#include "engine/pipeline/lost_track.h"
#include "engine/pipeline/runner.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/session.h"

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

// --set lost_track.KEY=VALUE tunes the detector, not the pipeline.
bool IsLostTrackSetting(const std::string& set) { return set.rfind("lost_track.", 0) == 0; }

// The pipeline's parameters: defaults, the file's sections, then the --set
// overrides, as settings the session applies over the defaults again.
Expected<std::vector<ParamSetting>> PipelineParameters(const LocalizerRegistry& registry, const LocalizeArgs& a,
                                                       std::string* params_yaml) {
  LS_ASSIGN_OR_RETURN(auto factory, registry.MakeFactory(a.pipeline));
  std::vector<ConfigView> views = factory->Parameters();
  if (!a.params_path.empty() && IsNav2ParamsFile(a.params_path)) {
    // nav2's layout (e.g. projects/nav2/amcl_defaults.yaml): its amcl node.
    if (a.pipeline != "amcl") {
      return InvalidArgument(a.params_path + ": a nav2 params file sets the amcl pipeline only, not " + a.pipeline);
    }
    LS_RETURN_IF_ERROR(LoadNav2AmclParams(a.params_path, views.front()));
  } else if (!a.params_path.empty()) {
    // A params file may hold several pipelines' sections; only ours apply.
    LS_RETURN_IF_ERROR(LoadConfigYamlFile(a.params_path, views, /*allow_unknown_sections=*/true));
  }
  for (const auto& set : a.sets) {
    if (!IsLostTrackSetting(set)) LS_RETURN_IF_ERROR(ApplyOverride(set, views));
  }
  std::vector<ParamSetting> params;
  for (const auto& view : views) {
    for (const auto& field : view.fields()) params.push_back({view.section(), field.info->key, view.GetText(field), 0});
  }
  *params_yaml = ConfigToYaml(views, true);
  return params;
}

// `localize` as a one-pipeline project: the log, its map (a file or built
// from the ground truth), the GT points; run through the session like the
// studio's and the report's runs.
Expected<Project> LocalizeProject(const LocalizerRegistry& registry, const LocalizeArgs& a, std::string* params_yaml) {
  if (!a.map_path.empty() && a.map_from_gt) return InvalidArgument("--map and --map-from-gt: give one of them");
  const LocalizerEntry* entry = registry.Find(a.pipeline);
  if (entry == nullptr) return registry.MakeFactory(a.pipeline).status();
  if (entry->needs_map && a.map_path.empty() && !a.map_from_gt) {
    return InvalidArgument("pipeline '" + a.pipeline +
                           "' needs a map: give --map MAP.yaml (or MAP.lsmap) or --map-from-gt");
  }
  if (!a.init.empty() && a.init != "gt" && a.init != "global") {
    LS_RETURN_IF_ERROR(ParseInitialPose(a.init, Trajectory{}, "--init").status());
  }
  Project project;
  project.name = a.pipeline;
  project.input.log = a.log_path;
  project.map.file = a.map_path;
  if (a.map_from_gt) project.map.build = "ground_truth";
  project.gt_points.file = a.gt_points_path;
  std::vector<ConfigView> lost_track{Bind("lost_track", project.lost_track)};
  for (const auto& set : a.sets) {
    if (IsLostTrackSetting(set)) LS_RETURN_IF_ERROR(ApplyOverride(set, lost_track));
  }
  LS_RETURN_IF_ERROR(ValidateConfig(project.lost_track, "lost_track"));
  PipelineSpec spec;
  spec.name = a.pipeline;
  spec.pipeline = a.pipeline;
  spec.seed = static_cast<std::uint64_t>(a.seed);
  spec.init = a.init;
  LS_ASSIGN_OR_RETURN(spec.params, PipelineParameters(registry, a, params_yaml));
  project.pipelines.push_back(std::move(spec));
  return project;
}

int RunLocalize(const LocalizeArgs& a, const std::shared_ptr<const LocalizerRegistry>& registry) {
  std::string params_yaml;
  auto project = LocalizeProject(*registry, a, &params_yaml);
  if (!project.ok()) return Fail(project.status());
  ProgressBar bar(a.pipeline);
  auto session = Session::Open(std::move(*project), registry, {.stream_log = true}, bar.Callback());
  if (!session.ok()) {
    bar.Finish();
    return Fail(session.status());
  }
  // --init against the log's ground truth, with the option's name in the message.
  if (auto init = ParseInitialPose(a.init, (*session)->ground_truth(), "--init"); !init.ok()) {
    bar.Finish();
    return Fail(init.status());
  }
  auto result = (*session)->RunPipeline(0, bar.Callback());
  bar.Finish();
  if (!result.ok()) return Fail(result.status());
  const PipelineRun& pipeline_run = **result;
  const RunResult* run = &pipeline_run.run;

  if (Status s = EnsureOutputDir(a.out_dir); !s.ok()) return Fail(s);
  const std::string dir = a.out_dir + "/";
  if (Status s = WriteTumTrajectory(dir + "trajectory.tum", run->trajectory); !s.ok()) return Fail(s);
  if (Status s = WriteOutput(a.out_dir, "diagnostics.csv", DiagnosticsCsv(run->diagnostics)); !s.ok()) return Fail(s);
  if (Status s = WriteOutput(a.out_dir, "params.yaml", params_yaml); !s.ok()) return Fail(s);
  const RunTimings& t = run->timings;
  nlohmann::ordered_json info{
      {"pipeline", a.pipeline},
      {"log", a.log_path},
      {"map", a.map_path.empty() ? (a.map_from_gt ? "built from ground truth" : "") : a.map_path},
      {"seed", a.seed},
      {"init", InitialPoseText(pipeline_run.initial)},
      {"poses", run->trajectory.size()},
      {"timings",
       {{"wall_s", t.total_s},
        {"cpu_s", t.cpu_s},
        {"updates", t.updates},
        {"update_median_ms", t.update_median_ms},
        {"update_p95_ms", t.update_p95_ms},
        {"log_duration_s", t.log_duration_s},
        {"real_time_factor", t.real_time_factor}}}};
  if (pipeline_run.lost_track) {
    const LostTrackResult& lost = *pipeline_run.lost_track;
    info["lost_track"] = {{"lost_s", lost.lost_s},
                          {"run_s", lost.run_s},
                          {"lost_scan_share", lost.lost_scan_share},
                          {"whole_run_lost", lost.whole_run_lost},
                          {"stretches", lost.stretches.size()}};
    if (Status s = WriteOutput(a.out_dir, "lost_track.csv", LostTrackCsv(lost)); !s.ok()) return Fail(s);
  }
  if (Status s = WriteOutput(a.out_dir, "run.json", info.dump(2) + "\n"); !s.ok()) return Fail(s);
  std::printf("%s: %zu poses, %zu updates, median update %.3f ms, %.2f s CPU (%.0fx real time)\n", a.pipeline.c_str(),
              run->trajectory.size(), t.updates, t.update_median_ms, t.cpu_s, t.real_time_factor);
  if (pipeline_run.lost_track) {
    for (const auto& line : LostTrackSummary(a.pipeline, *pipeline_run.lost_track)) std::printf("%s\n", line.c_str());
  }

  // The run succeeded; a log too short (or without the overlap) to evaluate
  // leaves its metrics out, with a warning.
  if (!pipeline_run.evaluation_error.empty()) {
    std::fprintf(stderr, "locstudio-batch: warning: no metrics.json: evaluation: %s\n",
                 pipeline_run.evaluation_error.c_str());
  }
  if (pipeline_run.evaluation) {
    const EvaluationResult& eval = *pipeline_run.evaluation;
    if (Status s = WriteOutput(a.out_dir, "metrics.json", ToJson(eval)); !s.ok()) return Fail(s);
    if (Status s = WriteOutput(a.out_dir, "metrics.md", ToMarkdownTable(eval)); !s.ok()) return Fail(s);
    std::printf("ATE (no alignment): rmse %.4f m over %zu poses\n", eval.ate.translation_m.rmse, eval.ate.pairs);
  }
  std::printf("wrote %strajectory.tum, diagnostics.csv, run.json\n", dir.c_str());
  return kExitOk;
}

}  // namespace

void RegisterLocalize(CLI::App& app, const BatchContext& context, int* exit_code) {
  auto args = std::make_shared<LocalizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "localize",
      "Run a localization pipeline over a log (on a map) and write its trajectory (TUM), per-scan "
      "diagnostics (CSV) and, when the log has ground truth, metrics.json (a run its ground truth cannot "
      "evaluate, e.g. a one-scan log, still succeeds: no metrics.json, a warning on stderr).");
  cmd->add_option("log", args->log_path, "log (CARMEN, TUM RGB-D folder, locstudio dataset)")->required();
  cmd->add_option("--pipeline", args->pipeline, "mcl, amcl, emcl2, lidar_odom, vo, vo_opencv_rgbd, vio_ekf or vacf")
      ->required();
  cmd->add_option("--map", args->map_path,
                  "map_server YAML, or an .lsmap hybrid map (its localization grid; its mask and GT points "
                  "unless --gt-points is given)");
  cmd->add_flag("--map-from-gt", args->map_from_gt, "build the map from the log's ground truth first");
  cmd->add_option("--init", args->init,
                  "gt (first ground-truth pose; the default when there is one), global, or "
                  "x,y,yaw");
  cmd->add_option("--params", args->params_path,
                  "YAML with the pipeline's parameter sections, or (amcl) a nav2 params file such as "
                  "projects/nav2/amcl_defaults.yaml");
  cmd->add_option("--set", args->sets,
                  "override a parameter, e.g. --set amcl.max_particles=3000 (or the lost-track detector's, "
                  "--set lost_track.min_duration_s=5)");
  cmd->add_option("--gt-points", args->gt_points_path, "ground-truth points CSV to evaluate at");
  cmd->add_option("--seed", args->seed, "random seed of the run")->capture_default_str();
  cmd->add_option("--out", args->out_dir, "output folder")->required();
  cmd->callback([args, registry = context.registry, exit_code] { *exit_code = RunLocalize(*args, registry); });
}

}  // namespace locstudio::batch
