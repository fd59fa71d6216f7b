#include "widgets/studio/seed_group.h"

#include <cmath>
#include <map>

namespace locstudio {

namespace {

struct MeanStd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
};

// Mean and sample standard deviation of the finite values.
MeanStd Summarize(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::isfinite(v)) sum += v, ++n;
  }
  if (n == 0) return {};
  MeanStd out;
  out.mean = sum / n;
  double sq = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) sq += (v - out.mean) * (v - out.mean);
  }
  out.std = n > 1 ? std::sqrt(sq / (n - 1)) : 0.0;
  return out;
}

}  // namespace

void SummarizeSeedRuns(RunRecord& group) {
  for (double RunMetrics::*m :
       {&RunMetrics::ate_rmse_m, &RunMetrics::ate_max_m, &RunMetrics::gt_rmse_xy_m, &RunMetrics::gt_rmse_yaw_deg,
        &RunMetrics::update_median_ms, &RunMetrics::wall_s, &RunMetrics::lost_share}) {
    std::vector<double> values;
    for (const auto& r : group.seed_runs) values.push_back(r->metrics.*m);
    const MeanStd s = Summarize(values);
    group.metrics.*m = s.mean;
    group.metrics_std.*m = s.std;
  }
}

RunRecord MakeSeedGroup(std::vector<std::shared_ptr<RunRecord>> runs, std::vector<std::string> seed_errors) {
  RunRecord group;
  if (runs.empty()) return group;
  const RunRecord& first = *runs.front();
  group.pipeline = first.pipeline;
  group.parameter_set = first.parameter_set;
  group.assignments = first.assignments;
  group.seed = first.seed;
  group.init = first.init;
  group.map_revision = first.map_revision;
  group.params = first.params;
  group.run = first.run;
  group.result = first.result;
  group.evaluation = first.evaluation;
  group.gt_points = first.gt_points;
  group.seed_runs = std::move(runs);
  group.seed_errors = std::move(seed_errors);
  SummarizeSeedRuns(group);
  return group;
}

ErrorBand SeedErrorBand(const RunRecord& group, Timestamp log_start) {
  // Per stamp, the error of each seed that has one there.
  std::map<Timestamp, std::vector<double>> at;
  std::size_t seeds = 0;
  for (const auto& r : group.seed_runs) {
    if (!r->evaluation) return {};
    const auto& ate = r->evaluation->ate;
    for (std::size_t i = 0; i < ate.stamps.size() && i < ate.errors_m.size(); ++i)
      at[ate.stamps[i]].push_back(ate.errors_m[i]);
    ++seeds;
  }
  ErrorBand band;
  for (const auto& [stamp, errors] : at) {
    if (errors.size() != seeds) continue;
    const MeanStd s = Summarize(errors);
    band.t_s.push_back(StampToSeconds(stamp - log_start));
    band.mean_m.push_back(s.mean);
    band.std_m.push_back(s.std);
  }
  return band;
}

}  // namespace locstudio
