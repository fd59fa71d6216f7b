#include "engine/report/seed_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <nlohmann/json.hpp>

#include "engine/io/csv_row.h"
#include "engine/project/session.h"
#include "engine/report/metrics.h"

namespace locstudio {
namespace {

std::string Number(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

double MetricValue(const std::vector<Metric>& metrics, const std::string& key, bool* found) {
  for (const Metric& m : metrics) {
    if (m.key == key) return m.value;
  }
  *found = false;
  return 0.0;
}

SeedSample SampleOf(int seed, const PipelineRun& run) {
  SeedSample s;
  s.seed = seed;
  if (!run.evaluation) {
    s.error = run.evaluation_error.empty() ? "not evaluated" : run.evaluation_error;
    return s;
  }
  const std::vector<Metric> metrics = MetricsOf(run);
  bool found = true;
  s.x_m = MetricValue(metrics, "gt_rmse_x_m", &found);
  s.y_m = MetricValue(metrics, "gt_rmse_y_m", &found);
  s.yaw_deg = MetricValue(metrics, "gt_rmse_yaw_deg", &found);
  s.xy_m = MetricValue(metrics, "gt_rmse_xy_m", &found);
  if (!found) {
    s.error = "no ground-truth point evaluated";
    return s;
  }
  s.ate_m = MetricValue(metrics, "ate_rmse_m", &found);
  s.real_time_factor = MetricValue(metrics, "real_time_factor", &found);
  s.ok = true;
  return s;
}

// The kidnap evaluation of a run on a log with kidnaps or from a global start.
void JudgeKidnaps(const Session& session, const PipelineRun& run, SeedSample* sample) {
  const Trajectory& gt = session.ground_truth();
  if (gt.empty() || run.run.trajectory.empty()) return;
  if (!session.kidnaps().empty()) {
    std::vector<RelocEventRecord> attempts;
    for (const RelocAttempt& a : run.run.relocalizations) attempts.push_back({a.stamp, a.accepted, a.pose});
    sample->kidnaps = EvaluateKidnaps(gt, run.run.trajectory, session.kidnaps(), attempts);
  }
  if (run.initial.global) sample->global_start = EvaluateGlobalStart(gt, run.run.trajectory, session.kidnaps());
}

void Summarize(SeedRow& row) {
  std::vector<double> x, y, yaw, xy, ate;
  for (const SeedSample& s : row.samples) {
    if (!s.ok) continue;
    x.push_back(s.x_m);
    y.push_back(s.y_m);
    yaw.push_back(s.yaw_deg);
    xy.push_back(s.xy_m);
    ate.push_back(s.ate_m);
  }
  row.x = SpreadOf(x);
  row.y = SpreadOf(y);
  row.yaw = SpreadOf(yaw);
  row.xy = SpreadOf(xy);
  row.ate = SpreadOf(ate);
}

// One seed: the project simulated at `seed`, every pipeline run on it.
Status RunSeed(const Project& base, const std::shared_ptr<const LocalizerRegistry>& registry, int seed,
               std::size_t index, std::size_t count, const ProgressFn& progress, const CancelToken& cancel,
               SeedTable& table) {
  Project project = base;
  project.input.seed = seed;
  for (PipelineSpec& spec : project.pipelines) spec.seed += static_cast<std::uint64_t>(seed);
  const double lo = static_cast<double>(index) / static_cast<double>(count);
  const double span = 1.0 / static_cast<double>(count);
  const std::string stage = "seed " + std::to_string(seed);
  ProgressFn open;
  if (progress) open = [&](double f, std::string_view) { progress(lo + 0.3 * span * f, stage + ": opening"); };
  auto session = Session::Open(project, registry, {.stream_log = true}, open, cancel);
  if (!session.ok()) return Status(session.status().code(), stage + ": " + session.status().message());
  for (std::size_t i = 0; i < project.pipelines.size(); ++i) {
    const PipelineSpec& spec = project.pipelines[i];
    ReportProgress(progress,
                   lo + span * (0.3 + 0.7 * static_cast<double>(i) / static_cast<double>(project.pipelines.size())),
                   stage + ": " + spec.name);
    auto run = (*session)->Run(spec, {}, {}, cancel);
    if (!run.ok() && cancel.cancelled()) return run.status();
    SeedSample sample;
    if (run.ok()) {
      sample = SampleOf(seed, **run);
      JudgeKidnaps(**session, **run, &sample);
    } else {
      sample.seed = seed;
      sample.error = run.status().message();
    }
    table.rows[i].samples.push_back(std::move(sample));
  }
  return Status::Ok();
}

}  // namespace

Spread SpreadOf(const std::vector<double>& values) {
  Spread s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  double sq = 0.0;
  for (double v : values) sq += (v - s.mean) * (v - s.mean);
  s.std = values.size() > 1 ? std::sqrt(sq / static_cast<double>(values.size() - 1)) : 0.0;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

Expected<SeedTable> RunSeedTable(const Project& project, std::shared_ptr<const LocalizerRegistry> registry,
                                 const std::vector<int>& seeds, const ProgressFn& progress, const CancelToken& cancel) {
  if (project.input.simulate.empty()) {
    return InvalidArgument(
        "seeds: a table over seeds needs a simulated input (input.simulate); a recorded log is one draw");
  }
  if (seeds.empty()) return InvalidArgument("seeds: give at least one seed");
  for (int s : seeds) {
    if (s < 0) return InvalidArgument("seeds: expected seeds >= 0, got " + std::to_string(s));
  }
  SeedTable table;
  table.title = project.report.title.empty() ? project.name : project.report.title;
  table.seeds = seeds;
  for (const PipelineSpec& spec : project.pipelines) table.rows.push_back({spec.name, {}, {}, {}, {}, {}, {}});
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    LS_RETURN_IF_ERROR(RunSeed(project, registry, seeds[k], k, seeds.size(), progress, cancel, table));
  }
  for (SeedRow& row : table.rows) Summarize(row);
  ReportProgress(progress, 1.0, "seeds done");
  return table;
}

std::string SeedTableCsv(const SeedTable& table) {
  std::string out = "pipeline,seed,ok,x_m,y_m,yaw_deg,xy_m,ate_m,real_time_factor,error\n";
  for (const SeedRow& row : table.rows) {
    for (const SeedSample& s : row.samples) {
      out += QuoteCsvField(row.pipeline) + "," + std::to_string(s.seed) + "," + (s.ok ? "1" : "0") + ",";
      if (s.ok) {
        out += Number(s.x_m, 4) + "," + Number(s.y_m, 4) + "," + Number(s.yaw_deg, 3) + "," + Number(s.xy_m, 4) + "," +
               Number(s.ate_m, 4) + "," + Number(s.real_time_factor, 2) + ",";
      } else {
        out += ",,,,,,";
      }
      out += QuoteCsvField(s.error) + "\n";
    }
  }
  return out;
}

std::string SeedTableMarkdown(const SeedTable& table) {
  const auto cell = [](const Spread& s, int decimals) {
    return s.n == 0 ? std::string("–") : Number(s.mean, decimals) + " ± " + Number(s.std, decimals);
  };
  std::string out = "| method | X (m) | Y (m) | θ (deg) | runs |\n|---|---|---|---|---|\n";
  for (const SeedRow& row : table.rows) {
    out += "| " + row.pipeline + " | " + cell(row.x, 3) + " | " + cell(row.y, 3) + " | " + cell(row.yaw, 2) + " | " +
           std::to_string(row.x.n) + "/" + std::to_string(row.samples.size()) + " |\n";
  }
  std::string seeds;
  for (int s : table.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  out += "\nRMSE at the ground-truth points (Eq. 7), mean ± sample std over the seeds " + seeds + ".\n";
  return out;
}

std::string SeedTableJson(const SeedTable& table) {
  const auto spread = [](const Spread& s) {
    return nlohmann::ordered_json{{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"max", s.max}};
  };
  nlohmann::ordered_json j;
  j["seeds"] = table.seeds;
  j["pipelines"] = nlohmann::ordered_json::array();
  for (const SeedRow& row : table.rows) {
    nlohmann::ordered_json samples = nlohmann::ordered_json::array();
    for (const SeedSample& s : row.samples) {
      nlohmann::ordered_json o{{"seed", s.seed}, {"ok", s.ok}};
      if (s.ok) {
        o["gt_rmse_x_m"] = s.x_m;
        o["gt_rmse_y_m"] = s.y_m;
        o["gt_rmse_yaw_deg"] = s.yaw_deg;
        o["gt_rmse_xy_m"] = s.xy_m;
        o["ate_rmse_m"] = s.ate_m;
        o["real_time_factor"] = s.real_time_factor;
      } else {
        o["error"] = s.error;
      }
      samples.push_back(o);
    }
    j["pipelines"].push_back({{"name", row.pipeline},
                              {"gt_rmse_x_m", spread(row.x)},
                              {"gt_rmse_y_m", spread(row.y)},
                              {"gt_rmse_yaw_deg", spread(row.yaw)},
                              {"gt_rmse_xy_m", spread(row.xy)},
                              {"ate_rmse_m", spread(row.ate)},
                              {"samples", samples}});
  }
  return j.dump(2);
}

}  // namespace locstudio
