#include "engine/study/study_points.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/parse.h"
#include "engine/core/rng.h"

namespace locstudio {

namespace {

std::string NumberText(double v, bool integer) {
  if (integer) return std::to_string(static_cast<long long>(std::llround(v)));
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// The grid's values of one parameter: its list, or `steps` over its range.
std::vector<std::string> GridValues(const StudyParameter& p) {
  if (!p.has_range) return p.values;
  std::vector<std::string> out;
  for (int i = 0; i < p.steps; ++i) {
    const std::string v = RangeValue(p, p.steps == 1 ? 0.5 : static_cast<double>(i) / (p.steps - 1));
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);  // an integer range may repeat
  }
  return out;
}

// A value at fraction u: of the range, or of the list (value floor(u * n)).
std::string ValueAt(const StudyParameter& p, double u) {
  if (p.has_range) return RangeValue(p, u);
  const auto n = static_cast<double>(p.values.size());
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(u * n), p.values.size() - 1);
  return p.values[i];
}

std::vector<StudyPoint> Grid(const Study& study) {
  std::vector<std::vector<std::string>> axes;
  for (const StudyParameter& p : study.parameters) axes.push_back(GridValues(p));
  std::vector<StudyPoint> points;
  std::vector<std::size_t> at(axes.size(), 0);
  while (true) {
    StudyPoint point;
    point.index = static_cast<int>(points.size());
    for (std::size_t j = 0; j < axes.size(); ++j) point.values.emplace_back(study.parameters[j].Name(), axes[j][at[j]]);
    points.push_back(std::move(point));
    std::size_t j = axes.size();  // the last parameter varies fastest
    while (j > 0 && ++at[j - 1] == axes[j - 1].size()) at[--j] = 0;
    if (j == 0) break;
  }
  return points;
}

// Latin hypercube (McKay et al. 1979): per parameter, the n strata in an
// order of its own (a Fisher-Yates shuffle), a uniform draw inside each.
std::vector<StudyPoint> Lhs(const Study& study) {
  Rng rng(study.sampling_seed);
  const auto n = static_cast<std::size_t>(study.points);
  std::vector<StudyPoint> points(n);
  for (std::size_t i = 0; i < n; ++i) points[i].index = static_cast<int>(i);
  for (const StudyParameter& p : study.parameters) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    for (std::size_t i = n; i > 1; --i) {
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(i) - 1))]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double u = (static_cast<double>(order[i]) + rng.Uniform()) / static_cast<double>(n);
      points[i].values.emplace_back(p.Name(), ValueAt(p, u));
    }
  }
  return points;
}

std::vector<StudyPoint> Random(const Study& study) {
  Rng rng(study.sampling_seed);
  std::vector<StudyPoint> points(static_cast<std::size_t>(study.points));
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].index = static_cast<int>(i);
    for (const StudyParameter& p : study.parameters) points[i].values.emplace_back(p.Name(), ValueAt(p, rng.Uniform()));
  }
  return points;
}

}  // namespace

std::string StudyPoint::Label() const {
  std::string s;
  for (const auto& [name, value] : values) s += (s.empty() ? "" : ", ") + name + "=" + value;
  return s;
}

std::string RangeValue(const StudyParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double v =
      p.log ? std::exp(std::log(p.low) + u * (std::log(p.high) - std::log(p.low))) : p.low + u * (p.high - p.low);
  return NumberText(std::clamp(v, p.low, p.high), p.integer);
}

Expected<std::vector<StudyPoint>> MakeStudyPoints(const Study& study) {
  if (study.parameters.empty()) return InvalidArgument("study " + study.name + ": no parameters to vary");
  switch (study.method) {
    case SamplingMethod::kGrid: {
      double count = 1.0;
      for (const StudyParameter& p : study.parameters) count *= static_cast<double>(GridValues(p).size());
      if (count > static_cast<double>(kMaxStudyPoints)) {
        return InvalidArgument("study " + study.name + ": the grid has " + NumberText(count, true) +
                               " points, more than " + std::to_string(kMaxStudyPoints));
      }
      return Grid(study);
    }
    case SamplingMethod::kList: {
      std::vector<StudyPoint> points(study.parameters.front().values.size());
      for (std::size_t i = 0; i < points.size(); ++i) {
        points[i].index = static_cast<int>(i);
        for (const StudyParameter& p : study.parameters) points[i].values.emplace_back(p.Name(), p.values[i]);
      }
      return points;
    }
    case SamplingMethod::kRandom: return Random(study);
    case SamplingMethod::kLhs: return Lhs(study);
  }
  return InvalidArgument("study: unknown sampling method");
}

std::vector<StudyRun> StudyRuns(const Study& study, const std::vector<StudyPoint>& points) {
  std::vector<StudyRun> runs;
  for (std::size_t project = 0; project < study.projects.size(); ++project) {
    for (int seed : study.seeds) {
      for (const StudyPoint& point : points) {
        for (const std::string& pipeline : study.pipelines) {
          runs.push_back({point.index, static_cast<int>(project), pipeline, seed});
        }
      }
    }
  }
  return runs;
}

bool InShard(int point, int index, int count) { return count <= 1 || point % count == index - 1; }

Expected<std::pair<int, int>> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto i = slash == std::string::npos ? std::nullopt : ParseInt(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : ParseInt(text.substr(slash + 1));
  if (!i || !n || *n < 1 || *i < 1 || *i > *n || *n > 1000000) {
    return InvalidArgument("--shard: expected i/n with 1 <= i <= n (e.g. 2/4), got '" + text + "'");
  }
  return std::make_pair(static_cast<int>(*i), static_cast<int>(*n));
}

}  // namespace locstudio
