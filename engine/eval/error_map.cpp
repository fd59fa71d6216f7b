// The spatial error heat map: associated pose pairs binned at the ground
// truth's position.

#include "engine/eval/error_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

namespace locstudio {

const FieldTable<ErrorMapConfig>& ErrorMapConfig::Fields() {
  static const auto table =
      FieldTable<ErrorMapConfig>()
          .Double("bin", &ErrorMapConfig::bin_m, "m", 0.01, 100.0, "side of a heat-map bin")
          .Choice("statistic", &ErrorMapConfig::statistic, {"mean", "max"},
                  "per-bin figure shown: the mean or the largest position error of the bin's poses")
          .Double("ramp_max", &ErrorMapConfig::ramp_max_m, "m", 0.0, 1000.0,
                  "error at the colour ramp's top (0: the largest bin's, at least 0.1 m)")
          .Choice("runs", &ErrorMapConfig::runs, {"best", "all"},
                  "the report's heat maps: the run with the lowest ATE RMSE, or every run");
  return table;
}

Status ErrorMapConfig::Validate() const {
  if (!(bin_m > 0.0) || !std::isfinite(bin_m)) return InvalidArgument("bin: must be > 0 m");
  if (statistic != "mean" && statistic != "max") {
    return InvalidArgument("statistic: expected mean or max, got '" + statistic + "'");
  }
  if (runs != "best" && runs != "all") return InvalidArgument("runs: expected best or all, got '" + runs + "'");
  return Status::Ok();
}

namespace {

Eigen::Vector2i BinOf(const Pose2& T_map_bins, double bin_m, const Eigen::Vector2d& p_map) {
  const Eigen::Vector2d p = T_map_bins.Inverse() * p_map;
  return {static_cast<int>(std::floor(p.x() / bin_m)), static_cast<int>(std::floor(p.y() / bin_m))};
}

}  // namespace

const ErrorMapBin* ErrorMap::BinAt(const Eigen::Vector2d& p_map) const {
  const Eigen::Vector2i b = BinOf(T_map_bins, bin_m, p_map);
  const auto it = std::lower_bound(bins.begin(), bins.end(), b, [](const ErrorMapBin& x, const Eigen::Vector2i& k) {
    return std::pair(x.iy, x.ix) < std::pair(k.y(), k.x());
  });
  return it != bins.end() && it->ix == b.x() && it->iy == b.y() ? &*it : nullptr;
}

Eigen::Vector2d ErrorMap::BinCenter(const ErrorMapBin& bin) const {
  return T_map_bins * Eigen::Vector2d((bin.ix + 0.5) * bin_m, (bin.iy + 0.5) * bin_m);
}

Expected<ErrorMap> ComputeErrorMap(const Trajectory& gt, const Trajectory& est, const Pose2& T_map_bins,
                                   const ErrorMapConfig& config, const AssociationConfig& association) {
  LS_RETURN_IF_ERROR(config.Validate());
  LS_RETURN_IF_ERROR(association.Validate());
  const std::vector<AssociatedPair> pairs = Associate(gt, est, association);
  if (pairs.empty()) {
    char within[32];
    std::snprintf(within, sizeof within, "%g", association.max_difference_s);
    return InvalidArgument("error map: no estimated pose of '" + est.name + "' within " + within +
                           " s of a ground-truth pose");
  }
  struct Sum {
    std::size_t n = 0;
    double sum = 0.0, max = 0.0;
  };
  std::map<std::pair<int, int>, Sum> sums;  // keyed (iy, ix): the bins' order
  for (const AssociatedPair& p : pairs) {
    const Eigen::Vector3d g = gt[p.gt_index].pose.translation();
    const Eigen::Vector3d e = est[p.est_index].pose.translation();
    const double err = std::hypot(e.x() - g.x(), e.y() - g.y());
    const Eigen::Vector2i b = BinOf(T_map_bins, config.bin_m, g.head<2>());
    Sum& s = sums[{b.y(), b.x()}];
    ++s.n;
    s.sum += err;
    s.max = std::max(s.max, err);
  }
  ErrorMap out;
  out.T_map_bins = T_map_bins;
  out.bin_m = config.bin_m;
  out.statistic = config.statistic;
  out.pairs = pairs.size();
  out.bins.reserve(sums.size());
  for (const auto& [key, s] : sums) {
    ErrorMapBin b;
    b.iy = key.first;
    b.ix = key.second;
    b.count = s.n;
    b.mean_m = s.sum / static_cast<double>(s.n);
    b.max_m = s.max;
    b.value_m = config.statistic == "max" ? b.max_m : b.mean_m;
    out.max_value_m = std::max(out.max_value_m, b.value_m);
    out.bins.push_back(b);
  }
  out.ramp_max_m = config.ramp_max_m > 0.0 ? config.ramp_max_m : std::max(out.max_value_m, 0.1);
  return out;
}

}  // namespace locstudio
