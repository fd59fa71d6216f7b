#pragma once
// The tables of Kang & Lee, "Robust robot localization with visually
// adaptive consensus filters in dynamic corridor environments", Sec. 4.3
// (Tables 4-7): per environment, the RMSE at the pre-surveyed ground-truth
// points in x, y and theta (Eq. 7) of each method, here over several seeds.
//
// One simulated run is one draw of the people's walks, the sensors' noise
// and the filters' random numbers. For each seed s of the table the project
// is opened again with its scenario simulated at input.seed = s (so its map
// is the project's map, or built from that log as the project says, and its
// ground-truth points are sampled from that log), and every pipeline runs
// with seed = its own seed + s. A figure's spread is the sample standard
// deviation over the seeds where the pipeline ran and was evaluated at the
// points; a run that fails is listed with its error, not averaged.
// Recorded logs have one draw only: a seed table needs `input.simulate`.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/eval/kidnap_eval.h"
#include "engine/pipeline/registry.h"
#include "engine/project/project.h"

namespace locstudio {

struct SeedSample {
  int seed = 0;
  bool ok = false;
  std::string error;                                       // why there is no figure (run failed, no points evaluated)
  double x_m = 0.0, y_m = 0.0, yaw_deg = 0.0, xy_m = 0.0;  // RMSE at the GT points, Eq. (7)
  double ate_m = 0.0;
  double real_time_factor = 0.0;
  // On a simulated log with kidnaps (engine/eval/kidnap_eval.h), whatever
  // the points gave; the global start when the pipeline started without a pose.
  std::optional<KidnapEvaluation> kidnaps;
  std::optional<KidnapOutcome> global_start;
};

struct Spread {
  int n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
};
Spread SpreadOf(const std::vector<double>& values);

struct SeedRow {
  std::string pipeline;  // the project's name of the pipeline
  std::vector<SeedSample> samples;
  Spread x, y, yaw, xy, ate;
};

struct SeedTable {
  std::string title;  // the report's title (the environment)
  std::vector<int> seeds;
  std::vector<SeedRow> rows;
};

// Opens `project` once per seed and runs all its pipelines; progress over
// the whole table. An error only for what stops every seed (not a
// simulated project, a seed that cannot be simulated or mapped).
Expected<SeedTable> RunSeedTable(const Project& project, std::shared_ptr<const LocalizerRegistry> registry,
                                 const std::vector<int>& seeds, const ProgressFn& progress = {},
                                 const CancelToken& cancel = {});

// seeds.csv: pipeline, seed, ok, x_m, y_m, yaw_deg, xy_m, ate_m,
// real_time_factor, error (one row per run).
std::string SeedTableCsv(const SeedTable& table);
// seeds.md: the paper's table shape, one row per method, "mean ± std" per
// column, the seeds below.
std::string SeedTableMarkdown(const SeedTable& table);
// The table as JSON (metrics.json's "seed_table"): seeds, and per pipeline
// the spreads and the samples.
std::string SeedTableJson(const SeedTable& table);

}  // namespace locstudio
