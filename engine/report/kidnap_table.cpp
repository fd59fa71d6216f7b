#include "engine/report/kidnap_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/io/csv_row.h"
#include "engine/report/report_html.h"

namespace locstudio {

namespace {

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), std::floor(q * static_cast<double>(v.size() - 1) + 0.5)));
  return v[i];
}

double Percent(int part, int whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

KidnapSummary Summarize(const SeedRow& row) {
  KidnapSummary s;
  s.pipeline = row.pipeline;
  std::vector<double> times, accepted, global;
  for (const SeedSample& sample : row.samples) {
    if (sample.global_start) {
      ++s.global_runs;
      s.global_true_positives += sample.global_start->true_positive;
      s.global_recovered += sample.global_start->recovered;
      if (sample.global_start->recovered) global.push_back(sample.global_start->recovery_s);
    }
    if (!sample.kidnaps) continue;
    const KidnapEvaluation& e = *sample.kidnaps;
    ++s.runs;
    s.attempts += e.attempts;
    s.accepted += e.accepted;
    s.false_relocalizations += e.false_relocalizations;
    s.triggers_while_tracking += e.triggers_while_tracking;
    if (s.kidnap_sizes.empty()) {
      for (const KidnapOutcome& k : e.kidnaps) s.kidnap_sizes.push_back(k.kidnap);
    }
    s.tp_by_kidnap.resize(std::max(s.tp_by_kidnap.size(), e.kidnaps.size()), 0);
    s.n_by_kidnap.resize(s.tp_by_kidnap.size(), 0);
    for (std::size_t k = 0; k < e.kidnaps.size(); ++k) {
      const KidnapOutcome& o = e.kidnaps[k];
      ++s.kidnaps;
      ++s.n_by_kidnap[k];
      s.true_positives += o.true_positive;
      s.tp_by_kidnap[k] += o.true_positive;
      s.recovered += o.recovered;
      if (o.recovered) times.push_back(o.recovery_s);
      if (std::isfinite(o.accepted_s)) accepted.push_back(o.accepted_s);
    }
  }
  s.recovery_median_s = Quantile(times, 0.5);
  s.recovery_p90_s = Quantile(times, 0.9);
  s.recovery_max_s = Quantile(times, 1.0);
  s.accepted_median_s = Quantile(accepted, 0.5);
  s.global_median_s = Quantile(global, 0.5);
  return s;
}

}  // namespace

std::vector<KidnapSummary> SummarizeKidnaps(const SeedTable& table) {
  std::vector<KidnapSummary> out;
  for (const SeedRow& row : table.rows) {
    KidnapSummary s = Summarize(row);
    if (s.runs > 0 || s.global_runs > 0) out.push_back(std::move(s));
  }
  return out;
}

std::string KidnapTableCsv(const SeedTable& table) {
  std::string out =
      "pipeline,seed,kidnap,t_s,translation_m,rotation_deg,recovered,recovery_s,true_positive,accepted_s,"
      "attempts,accepted,false_relocalizations,triggers_while_tracking\n";
  for (const SeedRow& row : table.rows) {
    for (const SeedSample& s : row.samples) {
      const std::string head = QuoteCsvField(row.pipeline) + "," + std::to_string(s.seed) + ",";
      const auto outcome = [&](int index, const KidnapOutcome& o) {
        out += head + std::to_string(index) + "," + Num(StampToSeconds(o.kidnap.stamp), 3) + "," +
               Num(o.kidnap.translation_m(), 3) + "," + Num(o.kidnap.rotation_deg(), 1) + "," +
               (o.recovered ? "1" : "0") + "," + Num(o.recovery_s, 3) + "," + (o.true_positive ? "1" : "0") + "," +
               Num(o.accepted_s, 3) + ",,,,\n";
      };
      if (s.global_start) outcome(0, *s.global_start);
      if (!s.kidnaps) continue;
      for (std::size_t k = 0; k < s.kidnaps->kidnaps.size(); ++k)
        outcome(static_cast<int>(k + 1), s.kidnaps->kidnaps[k]);
      const KidnapEvaluation& e = *s.kidnaps;
      out += head + "attempts,,,,,,,,," + std::to_string(e.attempts) + "," + std::to_string(e.accepted) + "," +
             std::to_string(e.false_relocalizations) + "," + std::to_string(e.triggers_while_tracking) + "\n";
    }
  }
  return out;
}

std::string KidnapTableMarkdown(const SeedTable& table) {
  std::string out =
      "| method | recovered ≤ 2 s | recovered | recovery median / p90 (s) | false relocalizations | attempts while "
      "tracking | global start ≤ 2 s |\n|---|---|---|---|---|---|---|\n";
  for (const KidnapSummary& s : SummarizeKidnaps(table)) {
    out += "| " + s.pipeline + " | " + std::to_string(s.true_positives) + "/" + std::to_string(s.kidnaps) + " (" +
           Num(Percent(s.true_positives, s.kidnaps), 1) + " %) | " + std::to_string(s.recovered) + "/" +
           std::to_string(s.kidnaps) + " | " + Num(s.recovery_median_s, 2) + " / " + Num(s.recovery_p90_s, 2) + " | ";
    out += s.relocalizes() ? std::to_string(s.false_relocalizations) + "/" + std::to_string(s.accepted) + " accepted"
                           : std::string("–");
    out += " | " + (s.relocalizes() ? std::to_string(s.triggers_while_tracking) + "/" + std::to_string(s.attempts)
                                    : std::string("–"));
    out += " | " +
           (s.global_runs > 0 ? std::to_string(s.global_true_positives) + "/" + std::to_string(s.global_runs)
                              : std::string("–")) +
           " |\n";
  }
  out +=
      "\nA kidnap is recovered when the estimate comes within 0.3 m and 10° of the truth and stays there for 1 s; "
      "a true positive when that happens within 2 s of the kidnap.\n";
  return out;
}

std::string KidnapTableJson(const SeedTable& table) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const KidnapSummary& s : SummarizeKidnaps(table)) {
    const auto finite = [](double v) {
      return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
    };
    j.push_back({{"pipeline", s.pipeline},
                 {"runs", s.runs},
                 {"kidnaps", s.kidnaps},
                 {"true_positives", s.true_positives},
                 {"recovered", s.recovered},
                 {"recovery_median_s", finite(s.recovery_median_s)},
                 {"recovery_p90_s", finite(s.recovery_p90_s)},
                 {"accepted_median_s", finite(s.accepted_median_s)},
                 {"attempts", s.attempts},
                 {"accepted", s.accepted},
                 {"false_relocalizations", s.false_relocalizations},
                 {"triggers_while_tracking", s.triggers_while_tracking},
                 {"tp_by_kidnap", s.tp_by_kidnap},
                 {"global_runs", s.global_runs},
                 {"global_true_positives", s.global_true_positives},
                 {"global_median_s", finite(s.global_median_s)}});
  }
  return j.dump(2);
}

void KidnapTableSection(std::ostringstream& out, const SeedTable& table) {
  const std::vector<KidnapSummary> rows = SummarizeKidnaps(table);
  if (rows.empty()) return;
  out << "<h3>Kidnapped robot</h3>\n<p class=note>Each kidnap of every seed's run: recovered when the estimate comes "
         "within 0.3 m and 10° of the truth and stays there for 1 s, a true positive when within 2 s of the kidnap "
         "(Chen et al., Sec. 7.3). False relocalizations: accepted relocalizations outside the tolerance; attempts "
         "while tracking: relocalizations tried while the estimate was right.</p>\n"
         "<table><tr><th class=l>method</th><th>true positives</th><th>recovered</th><th>recovery median / p90 / max "
         "[s]</th><th>to an accepted pose, median [s]</th><th>false relocalizations</th><th>attempts while "
         "tracking</th><th>global start ≤ 2 s</th><th>global start median [s]</th></tr>\n";
  for (const KidnapSummary& s : rows) {
    out << "<tr><td class=l>" << HtmlEscape(s.pipeline) << "</td><td>" << s.true_positives << "/" << s.kidnaps << " ("
        << Num(Percent(s.true_positives, s.kidnaps), 1) << " %)</td><td>" << s.recovered << "/" << s.kidnaps
        << "</td><td>" << Num(s.recovery_median_s, 2) << " / " << Num(s.recovery_p90_s, 2) << " / "
        << Num(s.recovery_max_s, 2) << "</td><td>" << (s.relocalizes() ? Num(s.accepted_median_s, 2) : "–")
        << "</td><td>"
        << (s.relocalizes() ? std::to_string(s.false_relocalizations) + " of " + std::to_string(s.accepted) : "–")
        << "</td><td>"
        << (s.relocalizes() ? std::to_string(s.triggers_while_tracking) + " of " + std::to_string(s.attempts) : "–")
        << "</td><td>"
        << (s.global_runs > 0 ? std::to_string(s.global_true_positives) + "/" + std::to_string(s.global_runs) : "–")
        << "</td><td>" << (s.global_runs > 0 ? Num(s.global_median_s, 2) : "–") << "</td></tr>\n";
  }
  out << "</table>\n";
}

std::optional<plots::PlotSpec> KidnapFigure(const SeedTable& table) {
  const std::vector<KidnapSummary> rows = SummarizeKidnaps(table);
  std::size_t kidnaps = 0;
  for (const KidnapSummary& s : rows) kidnaps = std::max(kidnaps, s.tp_by_kidnap.size());
  if (kidnaps == 0) return std::nullopt;
  plots::PlotSpec spec;
  spec.kind = plots::PlotKind::kBars;
  spec.title = "Kidnaps recovered within 2 s (Fig. 16)";
  spec.y_label = "true positives";
  spec.y_unit = "%";
  spec.y_from_zero = true;
  spec.y_max = 100.0;
  for (const KidnapSummary& s : rows) {
    if (s.tp_by_kidnap.empty()) continue;
    if (spec.categories.empty()) {
      for (std::size_t k = 0; k < s.kidnap_sizes.size(); ++k) {
        spec.categories.push_back("K" + std::to_string(k + 1) + ": " + Num(s.kidnap_sizes[k].translation_m(), 1) +
                                  " m, " + Num(s.kidnap_sizes[k].rotation_deg(), 0) + "°");
      }
    }
    plots::Series series;
    series.name = s.pipeline;
    for (std::size_t k = 0; k < kidnaps; ++k) {
      const bool have = k < s.tp_by_kidnap.size();
      series.y.push_back(have ? Percent(s.tp_by_kidnap[k], s.n_by_kidnap[k]) : 0.0);
    }
    spec.series.push_back(std::move(series));
  }
  spec.categories.resize(kidnaps, "");
  return spec;
}

}  // namespace locstudio
