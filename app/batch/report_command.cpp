// locstudio-batch report: a project's pipelines run, evaluated and written
// up as a self-contained HTML report (engine/report/report.h).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/report/report.h"

namespace locstudio::batch {

namespace {

struct ReportArgs {
  std::string project;
  std::string out;
  std::string compare;
  std::string param_set;
  bool reuse = false;
  double fail_on_regression_pct = -1.0;
  std::string seeds;
};

// "11,12,13" or "11-15" (or a mix: "1,4-6").
Expected<std::vector<int>> ParseSeeds(const std::string& text) {
  std::vector<int> seeds;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    int lo = 0, hi = 0, used = 0;
    const bool range = std::sscanf(item.c_str(), "%d-%d%n", &lo, &hi, &used) == 2;
    const bool one = !range && std::sscanf(item.c_str(), "%d%n", &lo, &used) == 1;
    if ((!range && !one) || used != static_cast<int>(item.size()) || lo < 0 || (range && hi < lo) ||
        (range && hi - lo > 999)) {
      return InvalidArgument("--seeds: expected seeds >= 0 as a list or ranges (e.g. 11,12 or 11-15), got '" + item +
                             "'");
    }
    for (int s = lo; s <= (range ? hi : lo); ++s) seeds.push_back(s);
    at = comma + 1;
  }
  return seeds;
}

int RunReport(const ReportArgs& a, const BatchContext& context) {
  ReportRequest request;
  request.out_dir = a.out;
  request.compare_dir = a.compare;
  request.reuse = a.reuse;
  request.param_set = a.param_set;
  request.regression_pct = a.fail_on_regression_pct;
  if (!a.seeds.empty()) {
    auto seeds = ParseSeeds(a.seeds);
    if (!seeds.ok()) return Fail(seeds.status());
    request.seeds = *seeds;
  }
  ProgressBar bar("report");
  auto summary = WriteProjectReport(a.project, context.registry, *context.plot_renderer, request, bar.Callback());
  bar.Finish();
  if (!summary.ok()) return Fail(summary.status());
  const ReportTimings& t = summary->timings;
  std::printf("%zu pipeline run(s), %zu reused; %.2f s (open %.2f, runs %.2f, maps %.2f, plots %.2f, write %.2f)\n",
              summary->runs_executed, summary->runs_reused, t.total_s, t.open_s, t.runs_s, t.render_s, t.plots_s,
              t.write_s);
  for (const auto& line : summary->lost_track) std::printf("%s\n", line.c_str());
  for (const auto& r : summary->regressions) std::printf("worse: %s\n", r.c_str());
  std::printf("report: %s\n", summary->index_html.c_str());
  if (a.fail_on_regression_pct >= 0 && !summary->regressions.empty()) {
    std::fprintf(stderr, "locstudio-batch: %zu accuracy metric(s) worse than %s by more than %g %%\n",
                 summary->regressions.size(), a.compare.c_str(), a.fail_on_regression_pct);
    return kExitRegression;
  }
  return kExitOk;
}

}  // namespace

void RegisterReport(CLI::App& app, const BatchContext& context, int* exit_code) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Run every pipeline of a project (simulating its log and building its map when the project says "
      "so, with the studio's mask.yaml beside it applied), evaluate them and write a self-contained HTML "
      "report (index.html with map renders, plots, tables, parameters and a manifest of input hashes) "
      "plus metrics.json/csv/md/tex.");
  cmd->add_option("project", args->project, "project.yaml")->required();
  cmd->add_option("--out", args->out, "report folder")->required();
  cmd->add_option("--compare", args->compare, "an older report folder: add a metrics diff (compare.json)");
  cmd->add_option("--param-set", args->param_set,
                  "run the pipelines with a parameter set of param_sets.yaml beside the project (the studio's sets)");
  cmd->add_flag("--reuse", args->reuse,
                "reuse the runs already in --out whose inputs, parameters, seed and program are unchanged");
  cmd->add_option("--fail-on-regression", args->fail_on_regression_pct,
                  "with --compare: exit with code 5 when an accuracy metric is worse by more than PCT percent")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seeds", args->seeds,
                  "also run every pipeline on the scenario simulated with each of these seeds (e.g. 11-15) and add "
                  "the table over seeds: RMSE at the GT points, mean and spread (seeds.csv, seeds.md)");
  cmd->callback([args, context, exit_code] {
    if (args->fail_on_regression_pct >= 0 && args->compare.empty()) {
      *exit_code = Fail(InvalidArgument("--fail-on-regression needs --compare OLD_DIR"));
      return;
    }
    *exit_code = RunReport(*args, context);
  });
}

}  // namespace locstudio::batch
