#pragma once
// The kidnap benchmark of a table over seeds (Chen et al., "A Study of
// Sensor-Fusion Mechanism for Mobile Robot Global Localization", Sec. 7.3,
// Fig. 16): per pipeline, over every seed's run of a simulated log with
// kidnaps (engine/eval/kidnap_eval.h), the share of kidnaps recovered
// within the deadline (true positives), the recovery times, the false
// relocalizations, the attempts made while the tracker was right, and the
// time to a correct pose from a global start. Fig. 16's bars: one group per
// kidnap of the scenario (its translation and rotation), one bar per method,
// the true-positive percentage over the seeds.

#include <sstream>
#include <string>
#include <vector>

#include "engine/plot/plot_spec.h"
#include "engine/report/seed_table.h"

namespace locstudio {

struct KidnapSummary {
  std::string pipeline;
  int runs = 0;  // runs with a kidnap evaluation
  int kidnaps = 0;
  int true_positives = 0;
  int recovered = 0;                                                           // at any time before the next kidnap
  double recovery_median_s = 0.0, recovery_p90_s = 0.0, recovery_max_s = 0.0;  // over the recovered
  double accepted_median_s = 0.0;  // from the kidnap to the first correct accepted attempt (reloc pipelines)
  int attempts = 0, accepted = 0, false_relocalizations = 0, triggers_while_tracking = 0;
  std::vector<int> tp_by_kidnap;  // per kidnap index of the scenario
  std::vector<int> n_by_kidnap;
  std::vector<Kidnap> kidnap_sizes;  // the first run's kidnaps (the scenario's, same for every seed)
  int global_runs = 0, global_true_positives = 0, global_recovered = 0;
  double global_median_s = 0.0;
  bool relocalizes() const { return attempts > 0; }
};

// One per pipeline row that has kidnap or global-start evaluations; empty
// when the table has none.
std::vector<KidnapSummary> SummarizeKidnaps(const SeedTable& table);

// kidnaps.csv: pipeline, seed, kidnap (1-based; 0 the global start),
// t_s, translation_m, rotation_deg, recovered, recovery_s, true_positive,
// accepted_s; then one "attempts" row per run: attempts, accepted,
// false_relocalizations, triggers_while_tracking.
std::string KidnapTableCsv(const SeedTable& table);
// kidnaps.md: one row per method.
std::string KidnapTableMarkdown(const SeedTable& table);
// metrics.json's "kidnap_table".
std::string KidnapTableJson(const SeedTable& table);
// The HTML table (nothing when there are no kidnaps).
void KidnapTableSection(std::ostringstream& out, const SeedTable& table);
// Fig. 16 as grouped bars; nullopt when there are no kidnaps.
std::optional<plots::PlotSpec> KidnapFigure(const SeedTable& table);

}  // namespace locstudio
