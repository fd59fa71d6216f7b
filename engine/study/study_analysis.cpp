#include "engine/study/study_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "engine/core/parse.h"

namespace locstudio {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::string* ValueOf(const StudyRow& row, const std::string& parameter) {
  for (const auto& [name, value] : row.params) {
    if (name == parameter) return &value;
  }
  return nullptr;
}

// The metric's values over `rows` (ok rows with the metric).
std::vector<double> Values(const std::vector<const StudyRow*>& rows, const std::string& metric) {
  std::vector<double> v;
  for (const StudyRow* r : rows) {
    const double x = r->Metric(metric);
    if (r->ok && std::isfinite(x)) v.push_back(x);
  }
  return v;
}

// Objective value, oriented so that lower is better.
double Cost(const PointSummary& p, const StudyObjective& o) {
  const double m = p.Mean(o.metric);
  return o.minimize ? m : -m;
}

bool Dominates(const PointSummary& a, const PointSummary& b, const std::vector<StudyObjective>& objectives) {
  bool better = false;
  for (const StudyObjective& o : objectives) {
    const double ca = Cost(a, o), cb = Cost(b, o);
    if (ca > cb) return false;
    if (ca < cb) better = true;
  }
  return better;
}

}  // namespace

double PointSummary::Mean(const std::string& metric) const {
  const auto it = metrics.find(metric);
  return it == metrics.end() || it->second.n == 0 ? kNaN : it->second.mean;
}

std::vector<PointSummary> SummarizePoints(const Study& study, const std::vector<StudyRow>& rows) {
  std::map<std::pair<int, std::size_t>, std::vector<const StudyRow*>> groups;
  for (const StudyRow& r : rows) {
    const auto p = static_cast<std::size_t>(std::find(study.pipelines.begin(), study.pipelines.end(), r.pipeline) -
                                            study.pipelines.begin());
    groups[{r.point, p}].push_back(&r);
  }
  std::vector<PointSummary> out;
  for (const auto& [key, group] : groups) {
    PointSummary s;
    s.point = key.first;
    s.pipeline = group.front()->pipeline;
    s.params = group.front()->params;
    s.runs = static_cast<int>(group.size());
    for (const StudyRow* r : group) s.failed += r->ok ? 0 : 1;
    for (const std::string& m : StudyMetricNames()) {
      const std::vector<double> v = Values(group, m);
      if (!v.empty()) s.metrics[m] = SpreadOf(v);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::size_t> ParetoFront(const std::vector<PointSummary>& points,
                                     const std::vector<StudyObjective>& objectives) {
  std::vector<std::size_t> front;
  if (objectives.empty()) return front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool complete = std::all_of(objectives.begin(), objectives.end(),
                                      [&](const StudyObjective& o) { return std::isfinite(points[i].Mean(o.metric)); });
    if (!complete) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      if (j == i) continue;
      const bool complete_j = std::all_of(objectives.begin(), objectives.end(), [&](const StudyObjective& o) {
        return std::isfinite(points[j].Mean(o.metric));
      });
      dominated = complete_j && Dominates(points[j], points[i], objectives);
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    return Cost(points[a], objectives.front()) < Cost(points[b], objectives.front());
  });
  return front;
}

namespace {

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(at);
  const double f = at - static_cast<double>(i);
  return i + 1 < sorted.size() ? sorted[i] + f * (sorted[i + 1] - sorted[i]) : sorted[i];
}

void AddEntry(std::vector<double> values, SensitivityCurve& c) {
  c.y.push_back(SpreadOf(values));
  std::sort(values.begin(), values.end());
  c.quartiles.push_back({Quantile(values, 0.25), Quantile(values, 0.5), Quantile(values, 0.75)});
}

}  // namespace

SensitivityCurve Sensitivity(const Study& study, const std::vector<StudyRow>& rows, std::size_t parameter,
                             const std::string& metric, int bins) {
  SensitivityCurve c;
  const StudyParameter& p = study.parameters.at(parameter);
  c.parameter = p.Name();
  c.metric = metric;
  const bool sampled = p.has_range && (study.method == SamplingMethod::kRandom || study.method == SamplingMethod::kLhs);
  if (!sampled) {
    // One entry per distinct value, in the order the values first appear.
    std::vector<std::string> order;
    std::map<std::string, std::vector<const StudyRow*>> by_value;
    for (const StudyRow& r : rows) {
      const std::string* v = ValueOf(r, c.parameter);
      if (v == nullptr) continue;
      if (by_value[*v].empty()) order.push_back(*v);
      by_value[*v].push_back(&r);
    }
    if (std::all_of(order.begin(), order.end(), [](const std::string& v) { return ParseDouble(v).has_value(); })) {
      std::sort(order.begin(), order.end(),
                [](const std::string& a, const std::string& b) { return *ParseDouble(a) < *ParseDouble(b); });
    }
    for (const std::string& v : order) {
      c.labels.push_back(v);
      const auto d = ParseDouble(v);
      c.x.push_back(d ? *d : kNaN);
      AddEntry(Values(by_value[v], metric), c);
    }
    return c;
  }
  // Quantile bins of the sampled values: equal counts of points per bin.
  c.binned = true;
  std::vector<std::pair<double, const StudyRow*>> sorted;
  for (const StudyRow& r : rows) {
    const std::string* v = ValueOf(r, c.parameter);
    if (v == nullptr) continue;
    if (const auto d = ParseDouble(*v)) sorted.emplace_back(*d, &r);
  }
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  const std::size_t n = sorted.size();
  const auto k = static_cast<std::size_t>(std::max(1, std::min<int>(bins, static_cast<int>(n))));
  for (std::size_t b = 0; b < k && n > 0; ++b) {
    const std::size_t lo = b * n / k, hi = (b + 1) * n / k;
    if (hi <= lo) continue;
    std::vector<const StudyRow*> members;
    double sum = 0.0;
    for (std::size_t i = lo; i < hi; ++i) members.push_back(sorted[i].second), sum += sorted[i].first;
    char label[64];
    std::snprintf(label, sizeof(label), "%.4g-%.4g", sorted[lo].first, sorted[hi - 1].first);
    c.labels.push_back(label);
    c.x.push_back(sum / static_cast<double>(hi - lo));
    AddEntry(Values(members, metric), c);
  }
  return c;
}

std::vector<HeatMap> GridHeatMaps(const Study& study, const std::vector<StudyRow>& rows, const std::string& metric,
                                  std::size_t max_pairs) {
  std::vector<HeatMap> maps;
  if (study.method != SamplingMethod::kGrid || study.parameters.size() < 2) return maps;
  for (std::size_t a = 0; a < study.parameters.size() && maps.size() < max_pairs; ++a) {
    for (std::size_t b = a + 1; b < study.parameters.size() && maps.size() < max_pairs; ++b) {
      HeatMap h;
      h.x_parameter = study.parameters[a].Name();
      h.y_parameter = study.parameters[b].Name();
      h.metric = metric;
      const SensitivityCurve xs = Sensitivity(study, rows, a, metric), ys = Sensitivity(study, rows, b, metric);
      h.xs = xs.labels, h.ys = ys.labels;
      std::map<std::pair<std::string, std::string>, std::vector<const StudyRow*>> cell_rows;
      for (const StudyRow& r : rows) {
        const std::string *x = ValueOf(r, h.x_parameter), *y = ValueOf(r, h.y_parameter);
        if (x != nullptr && y != nullptr) cell_rows[{*x, *y}].push_back(&r);
      }
      h.cells.assign(h.ys.size(), std::vector<Spread>(h.xs.size()));
      for (std::size_t iy = 0; iy < h.ys.size(); ++iy) {
        for (std::size_t ix = 0; ix < h.xs.size(); ++ix) {
          h.cells[iy][ix] = SpreadOf(Values(cell_rows[{h.xs[ix], h.ys[iy]}], metric));
        }
      }
      maps.push_back(std::move(h));
    }
  }
  return maps;
}

std::vector<BestPoint> BestPoints(const std::vector<PointSummary>& points, const std::vector<std::size_t>& front,
                                  const std::vector<StudyObjective>& objectives) {
  std::vector<BestPoint> best;
  for (const StudyObjective& o : objectives) {
    std::size_t pick = points.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!std::isfinite(points[i].Mean(o.metric))) continue;
      if (pick == points.size() || Cost(points[i], o) < Cost(points[pick], o)) pick = i;
    }
    if (pick < points.size()) best.push_back({"best " + o.metric, pick});
  }
  if (objectives.size() >= 2 && front.size() >= 2) {
    // The balanced point: nearest the ideal corner, each objective scaled to [0, 1] over the front.
    std::vector<double> lo(objectives.size(), std::numeric_limits<double>::infinity());
    std::vector<double> hi(objectives.size(), -std::numeric_limits<double>::infinity());
    for (std::size_t i : front) {
      for (std::size_t k = 0; k < objectives.size(); ++k) {
        lo[k] = std::min(lo[k], Cost(points[i], objectives[k]));
        hi[k] = std::max(hi[k], Cost(points[i], objectives[k]));
      }
    }
    std::size_t pick = front.front();
    double pick_d = std::numeric_limits<double>::infinity();
    for (std::size_t i : front) {
      double d = 0.0;
      for (std::size_t k = 0; k < objectives.size(); ++k) {
        const double span = hi[k] - lo[k];
        const double u = span > 0.0 ? (Cost(points[i], objectives[k]) - lo[k]) / span : 0.0;
        d += u * u;
      }
      if (d < pick_d) pick = i, pick_d = d;
    }
    std::string names;
    for (const StudyObjective& o : objectives) names += (names.empty() ? "" : ", ") + o.metric;
    best.push_back({"balanced (" + names + ")", pick});
  }
  return best;
}

std::vector<ParameterSet> BestParameterSets(const Study& study, const Project& project,
                                            const std::vector<PointSummary>& points,
                                            const std::vector<BestPoint>& best) {
  std::vector<ParameterSet> sets;
  for (const BestPoint& b : best) {
    const PointSummary& p = points.at(b.summary);
    ParameterSet set;
    set.name = study.name + " " + b.why + " (point " + std::to_string(p.point) + ")";
    for (const PipelineSpec& spec : project.pipelines) {
      PipelineSpec tuned = spec;
      if (spec.name == p.pipeline) {
        for (const auto& [name, value] : p.params) {
          const auto dot = name.find('.');
          tuned.Set(name.substr(0, dot), name.substr(dot + 1), value);
        }
      }
      set.seeds[spec.name] = spec.seed;
      std::vector<std::string>& assignments = set.assignments[spec.name];
      for (const ParamSetting& s : tuned.params) assignments.push_back(s.section + "." + s.key + "=" + s.value);
      if (assignments.empty()) set.assignments.erase(spec.name);
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

double FrontAxisEnd(const std::vector<PointSummary>& points, const std::vector<std::size_t>& front,
                    const std::string& metric) {
  std::vector<double> all;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double front_max = -kInf;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double v = points[i].Mean(metric);
    if (!std::isfinite(v)) continue;
    all.push_back(v);
    if (std::find(front.begin(), front.end(), i) != front.end()) front_max = std::max(front_max, v);
  }
  if (all.empty() || !std::isfinite(front_max)) return kInf;
  std::sort(all.begin(), all.end());
  const double cap = std::max(front_max > 0.0 ? 3.0 * front_max : front_max + 1.0, all[all.size() / 2]);
  return all.back() <= 2.0 * cap ? kInf : cap;
}

}  // namespace locstudio
