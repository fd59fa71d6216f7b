// locstudio-batch example: writes the embedded example run (ground truth,
// estimate, ground-truth points) so the tools can be tried with no data.

#include <CLI/CLI.hpp>

#include <cstdio>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "engine/core/config_io.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/trajectory_io.h"
#include "engine/sim/synthetic_run.h"

namespace locstudio::batch {

namespace {

struct ExampleArgs {
  std::string out_dir;
  std::vector<std::string> sets;
};

int RunExample(const ExampleArgs& a) {
  SyntheticRunConfig config;
  std::vector<ConfigView> views{Bind("synthetic_run", config)};
  for (const auto& set : a.sets) {
    if (Status s = ApplyOverride(set, views); !s.ok()) return Fail(s);
  }
  if (Status s = ValidateConfig(config, "synthetic_run"); !s.ok()) return Fail(s);
  const SyntheticRun run = MakeSyntheticRun(config);
  if (Status s = EnsureOutputDir(a.out_dir); !s.ok()) return Fail(s);
  const std::string dir = a.out_dir + "/";
  for (Status s :
       {WriteTumTrajectory(dir + "ground_truth.tum", run.ground_truth),
        WriteTumTrajectory(dir + "estimate.tum", run.estimate), WriteGtPointsCsv(dir + "gt_points.csv", run.gt_points),
        WriteOutput(a.out_dir, "synthetic_run.yaml", ConfigToYaml(views, true))}) {
    if (!s.ok()) return Fail(s);
  }
  std::printf("wrote %sground_truth.tum, estimate.tum (%zu poses, %.1f m) and gt_points.csv (%zu points)\n",
              dir.c_str(), run.ground_truth.size(), run.ground_truth.PathLength(), run.gt_points.size());
  return kExitOk;
}

}  // namespace

void RegisterExample(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ExampleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "example",
      "Write the embedded example: a synthetic corridor-loop run with ground truth, a drifting estimate "
      "and ground-truth points.");
  cmd->add_option("--out", args->out_dir, "output folder")->required();
  cmd->add_option("--set", args->sets, "override a parameter, e.g. --set synthetic_run.seed=7");
  cmd->callback([args, exit_code] { *exit_code = RunExample(*args); });
}

}  // namespace locstudio::batch
