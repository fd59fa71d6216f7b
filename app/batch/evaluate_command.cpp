// locstudio-batch evaluate: trajectory accuracy against ground truth.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "engine/core/config_io.h"
#include "engine/eval/eval_report.h"
#include "engine/eval/evaluation.h"
#include "engine/io/csv_row.h"
#include "engine/io/format.h"
#include "engine/io/gt_points_io.h"

namespace locstudio::batch {

namespace {

struct EvaluateArgs {
  std::string gt_path;
  std::string est_path;
  std::string gt_points_path;
  std::string config_path;
  std::string out_dir;
  std::vector<std::string> sets;
  // Flags that map onto EvaluationConfig fields; empty = keep.
  std::string align, delta, delta_unit, max_difference, offset, align_first;
  bool per_pair = false;
};

std::string PerPairCsv(const EvaluationResult& r) {
  std::ostringstream out;
  out << "stamp_s,ate_translation_m\n";
  for (std::size_t i = 0; i < r.ate.stamps.size(); ++i) {
    out << FormatSeconds(r.ate.stamps[i], 6) << "," << r.ate.errors_m[i] << "\n";
  }
  return out.str();
}

std::string RpeCsv(const EvaluationResult& r) {
  std::ostringstream out;
  out << "stamp_s,rpe_translation_m,rpe_rotation_deg\n";
  for (std::size_t i = 0; i < r.rpe.stamps.size(); ++i) {
    out << FormatSeconds(r.rpe.stamps[i], 6) << "," << r.rpe.translation_errors_m[i] << ","
        << r.rpe.rotation_errors_deg[i] << "\n";
  }
  return out.str();
}

std::string GtPointsCsv(const GtPointsResult& g) {
  std::ostringstream out;
  out << "name,stamp_s,matched,dx_m,dy_m,dyaw_deg,est_x_m,est_y_m,est_yaw_deg\n";
  for (const auto& p : g.points) {
    out << QuoteCsvField(p.name) << "," << FormatSeconds(p.stamp, 6) << "," << (p.matched ? 1 : 0) << "," << p.dx_m
        << "," << p.dy_m << "," << p.dyaw_deg << "," << p.est_x_m << "," << p.est_y_m << ","
        << p.est_yaw_rad * 180.0 / M_PI << "\n";
  }
  return out.str();
}

int RunEvaluate(const EvaluateArgs& a) {
  EvaluationConfig config;
  std::vector<ConfigView> views{Bind("evaluate", config)};
  if (!a.config_path.empty()) {
    if (Status s = LoadConfigYamlFile(a.config_path, views); !s.ok()) return Fail(s);
  }
  const std::pair<const char*, const std::string*> flags[] = {{"align", &a.align},
                                                              {"rpe_delta", &a.delta},
                                                              {"rpe_delta_unit", &a.delta_unit},
                                                              {"max_difference", &a.max_difference},
                                                              {"offset", &a.offset},
                                                              {"align_first_n", &a.align_first}};
  for (const auto& [key, value] : flags) {
    if (value->empty()) continue;
    if (Status s = views[0].SetFromText(key, *value); !s.ok()) return Fail(s);
  }
  for (const auto& set : a.sets) {
    if (Status s = ApplyOverride(set, views); !s.ok()) return Fail(s);
  }
  if (Status s = ValidateConfig(config, "evaluate"); !s.ok()) return Fail(s);

  auto gt = LoadTrajectory(a.gt_path);
  if (!gt.ok()) return Fail(gt.status());
  auto est = LoadTrajectory(a.est_path);
  if (!est.ok()) return Fail(est.status());
  std::vector<GroundTruthPoint> points;
  if (!a.gt_points_path.empty()) {
    auto p = ReadGtPointsCsv(a.gt_points_path);
    if (!p.ok()) return Fail(p.status());
    points = std::move(*p);
  }
  auto result = Evaluate(*gt, *est, config, a.gt_points_path.empty() ? nullptr : &points);
  if (!result.ok()) return Fail(result.status());

  if (Status s = EnsureOutputDir(a.out_dir); !s.ok()) return Fail(s);
  const std::pair<const char*, std::string> outputs[] = {
      {"metrics.json", ToJson(*result, a.per_pair)},
      {"metrics.md", ToMarkdownTable(*result)},
      {"metrics.csv", ToCsvTable(*result)},
      {"metrics.tex", ToLatexTable(*result)},
      {"ate_errors.csv", PerPairCsv(*result)},
      {"rpe_errors.csv", RpeCsv(*result)},
      {"evaluate.yaml", ConfigToYaml(views, /*with_comments=*/true)},
  };
  for (const auto& [name, content] : outputs) {
    if (Status s = WriteOutput(a.out_dir, name, content); !s.ok()) return Fail(s);
  }
  if (result->gt_points) {
    if (Status s = WriteOutput(a.out_dir, "gt_points.csv", GtPointsCsv(*result->gt_points)); !s.ok()) return Fail(s);
  }
  std::printf("%s\nwrote %s/metrics.json\n", ToMarkdownTable(*result).c_str(), a.out_dir.c_str());
  return kExitOk;
}

}  // namespace

void RegisterEvaluate(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Evaluate an estimated trajectory against ground truth: ATE and RPE after alignment, RMSE at ground-truth "
      "points (x, y, theta), MAX/MEAN/RMS/SSE tables. Trajectories may be TUM or KITTI files, or logs with "
      "ground truth (CARMEN corrected poses, TUM RGB-D folders, locstudio datasets).");
  cmd->add_option("--gt", args->gt_path, "ground-truth trajectory or log")->required();
  cmd->add_option("--est", args->est_path, "estimated trajectory")->required();
  cmd->add_option("--out", args->out_dir, "output folder (metrics.json, metrics.md/.csv/.tex, per-pair errors)")
      ->required();
  cmd->add_option("--gt-points", args->gt_points_path, "ground-truth points CSV (name,stamp_s,x_m,y_m,yaw_deg)");
  cmd->add_option("--align", args->align, "alignment of the estimate onto ground truth: se3, sim3, se2 or none");
  cmd->add_option("--align-first", args->align_first,
                  "estimate the alignment from the first N pairs only (1 = origin only; 0 = all)");
  cmd->add_option("--delta", args->delta, "RPE delta (default 1)");
  cmd->add_option("--delta-unit", args->delta_unit, "RPE delta unit: s (seconds), f (frames) or m (metres)");
  cmd->add_option("--max-diff", args->max_difference, "largest stamp difference of an associated pair, s");
  cmd->add_option("--offset", args->offset, "time offset added to the estimate's stamps, s");
  cmd->add_option("--config", args->config_path, "YAML file with an 'evaluate' section");
  cmd->add_option("--set", args->sets, "override a parameter, e.g. --set evaluate.max_difference=0.05");
  cmd->add_flag("--per-pair", args->per_pair, "include per-pair errors in metrics.json");
  cmd->callback([args, exit_code] { *exit_code = RunEvaluate(*args); });
}

}  // namespace locstudio::batch
