#pragma once
// A run over several seeds (Qt-free): the same parameter set run once per
// seed, each through Session::Run, summed up as one record of the runs
// table — the mean of each metric with its (sample) standard deviation —
// and as a band in the error plot: the mean ± std of the position error
// over time across the seeds.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/time.h"
#include "widgets/studio/run_job.h"

namespace locstudio {

// The record of a run over seeds from its per-seed records (at least one,
// in seed order) and the errors of the seeds that failed ("seed 4: why").
// It takes the first record's pipeline, set, parameters and map, and its
// run for the map view.
RunRecord MakeSeedGroup(std::vector<std::shared_ptr<RunRecord>> runs, std::vector<std::string> seed_errors);

// Recomputes `group.metrics` (means over the seeds with a value) and
// `group.metrics_std` (sample standard deviations; 0 for one value) from
// its seed_runs, e.g. after their GT-point errors changed.
void SummarizeSeedRuns(RunRecord& group);

struct ErrorBand {
  std::vector<double> t_s;     // s from the log's start
  std::vector<double> mean_m;  // mean position error over the seeds
  std::vector<double> std_m;   // their standard deviation
};

// The band over the stamps at which every seed has an ATE error; empty
// without an evaluation.
ErrorBand SeedErrorBand(const RunRecord& group, Timestamp log_start);

}  // namespace locstudio
