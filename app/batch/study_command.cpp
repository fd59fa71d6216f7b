// locstudio-batch study: parameter studies (engine/study).
//   study STUDY.yaml --out DIR [--jobs N] [--shard i/n]   run (or resume) the points
//   study merge DIR... --out DIR                          shards -> one study folder
//   study report DIR --out DIR                            the HTML page, points, front, best sets
//   study compare DIR_A DIR_B                             same results? (timing metrics left out)

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <tuple>
#include <string>
#include <vector>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/study/study_merge.h"
#include "engine/study/study_report.h"
#include "engine/study/study_runner.h"

namespace locstudio::batch {

namespace {

struct StudyArgs {
  std::string study;
  std::string out;
  int jobs = 1;
  std::string shard;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  std::string report_dir;
  std::string report_out;
  std::vector<std::string> compare_dirs;
};

int RunStudyCommand(const StudyArgs& a, const BatchContext& context) {
  if (a.study.empty()) return Fail(InvalidArgument("study: give STUDY.yaml (or a subcommand: merge)"));
  if (a.out.empty()) return Fail(InvalidArgument("study: --out DIR is required"));
  auto study = LoadStudy(a.study, *context.registry);
  if (!study.ok()) return Fail(study.status());
  StudyRunOptions options;
  options.out_dir = a.out;
  options.jobs = a.jobs;
  if (!a.shard.empty()) {
    auto shard = ParseShard(a.shard);
    if (!shard.ok()) return Fail(shard.status());
    options.shard_index = shard->first, options.shard_count = shard->second;
  }
  ProgressBar bar("study");
  auto summary = RunStudy(*study, context.registry, options, bar.Callback());
  bar.Finish();
  if (!summary.ok()) return Fail(summary.status());
  const StudySummary& s = *summary;
  std::printf(
      "study %s: %zu runs in this shard, %zu already done, %zu run now (%zu failed); %.2f s (open %.2f, runs %.2f, "
      "study's own %.2f CPU-s over %d job(s), %.1f %% of the runs' time)\n",
      study->name.c_str(), s.runs, s.skipped, s.ran, s.failed, s.wall_s, s.open_s, s.run_s, s.overhead_s, a.jobs,
      s.run_s > 0 ? 100.0 * s.overhead_s / s.run_s : 0.0);
  std::printf("results: %s/results.csv\n", a.out.c_str());
  return kExitOk;
}

int RunMerge(const StudyArgs& a, const BatchContext& context) {
  auto file = StudyFileOf(a.merge_dirs.front());
  if (!file.ok()) return Fail(file.status());
  auto study = LoadStudy(*file, *context.registry);
  if (!study.ok()) return Fail(study.status());
  auto summary = MergeStudyShards(*study, a.merge_dirs, a.merge_out);
  if (!summary.ok()) return Fail(summary.status());
  std::printf("merged %zu shard(s): %zu rows (%zu found twice, kept once) into %s\n", summary->shards, summary->rows,
              summary->duplicates, a.merge_out.c_str());
  return kExitOk;
}

int RunReport(const StudyArgs& a, const BatchContext& context) {
  auto summary = WriteStudyReport(a.report_dir, a.report_out, *context.registry, *context.plot_renderer);
  if (!summary.ok()) return Fail(summary.status());
  std::printf("%zu rows, %zu points, %zu on the Pareto front, %zu best set(s) in %s/param_sets.yaml\nreport: %s\n",
              summary->rows, summary->points, summary->front, summary->sets, a.report_out.c_str(),
              summary->index_html.c_str());
  return kExitOk;
}

int RunCompare(const StudyArgs& a) {
  std::vector<std::vector<StudyRow>> rows;
  for (const std::string& dir : a.compare_dirs) {
    auto r = ReadStudyRows(dir);
    if (!r.ok()) return Fail(r.status());
    if (r->empty()) return Fail(InvalidArgument(dir + ": no study rows"));
    // Study order without the study file: by project, seed, point, pipeline as written.
    std::stable_sort(r->begin(), r->end(), [](const StudyRow& x, const StudyRow& y) {
      return std::tie(x.project, x.seed, x.point, x.pipeline) < std::tie(y.project, y.seed, y.point, y.pipeline);
    });
    rows.push_back(std::move(*r));
  }
  std::string why;
  if (!SameResults(rows[0], rows[1], &why)) {
    std::printf("different: %s\n", why.c_str());
    return kExitRegression;
  }
  std::printf("same results: %zu rows (timing metrics left out)\n", rows[0].size());
  return kExitOk;
}

}  // namespace

void RegisterStudy(CLI::App& app, const BatchContext& context, int* exit_code) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Run a parameter study (study.yaml: projects, pipelines, the parameters to vary by grid, list, random or "
      "Latin hypercube, the seeds, the metrics): one row per run in DIR/rows.jsonl and DIR/results.csv; runs "
      "already in DIR are skipped, so a killed study resumes. --shard i/n runs a deterministic 1/n of the points "
      "(for GNU parallel or a Slurm job array); 'study merge' joins the shards.");
  cmd->add_option("study", args->study, "study.yaml");
  cmd->add_option("--out", args->out, "study folder (created; resumed when it holds this study's rows)");
  cmd->add_option("--jobs", args->jobs, "runs at once on this machine (threads)")->check(CLI::Range(1, 256));
  cmd->add_option("--shard", args->shard, "run shard i of n (1-based): the points p with p mod n = i - 1");
  CLI::App* merge = cmd->add_subcommand(
      "merge", "Merge study shards (same study file, same program) into one study folder, rows in study order.");
  merge->add_option("dirs", args->merge_dirs, "the shards' --out folders")->required();
  merge->add_option("--out", args->merge_out, "the merged study folder")->required();
  merge->callback([args, context, exit_code] { *exit_code = RunMerge(*args, context); });
  CLI::App* report = cmd->add_subcommand(
      "report",
      "Write a study folder up as HTML: Pareto fronts, sensitivity plots, heat maps of grids, the best sets as "
      "param_sets.yaml entries for the studio.");
  report->add_option("dir", args->report_dir, "a study folder (run or merged)")->required();
  report->add_option("--out", args->report_out, "the report folder")->required();
  report->callback([args, context, exit_code] { *exit_code = RunReport(*args, context); });
  CLI::App* compare =
      cmd->add_subcommand("compare",
                          "Whether two study folders hold the same results row for row (the timing metrics left out); "
                          "exit code 5 when they differ.");
  compare->add_option("dirs", args->compare_dirs, "two study folders")->required()->expected(2);
  compare->callback([args, exit_code] { *exit_code = RunCompare(*args); });
  cmd->callback([cmd, args, context, exit_code] {
    if (cmd->got_subcommand("merge") || cmd->got_subcommand("report") || cmd->got_subcommand("compare")) return;
    *exit_code = RunStudyCommand(*args, context);
  });
}

}  // namespace locstudio::batch
