#include "engine/mapping/grid_mapper.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

namespace locstudio {

namespace {

constexpr double kMaxCells = 2.0e8;  // same limit as LogOddsGrid::GrowToContain

// The pose of `scan` in the trajectory, when the config maps it.
std::optional<Pose2> PoseOf(const LaserScan& scan, const Trajectory& T_map_base, const GridMapperConfig& config) {
  if (!config.laser.empty() && scan.sensor != config.laser) return std::nullopt;
  const std::optional<Pose3> pose = T_map_base.At(scan.stamp, InterpolationMode::kSE2);
  if (!pose) return std::nullopt;
  return pose->ToPose2();
}

}  // namespace

const FieldTable<GridMapperConfig>& GridMapperConfig::Fields() {
  using C = GridMapperConfig;
  static const auto table =
      FieldTable<C>()
          .Double("resolution", &C::resolution_m, "m", 0.005, 10.0, "cell size")
          .Double("prob_hit", &C::prob_hit, "", 0.5, 0.999, "occupancy probability of a beam's endpoint cell")
          .Double("prob_miss", &C::prob_miss, "", 0.001, 0.5, "occupancy probability of a cell a beam crosses")
          .Double("clamp_min", &C::clamp_min, "", 0.001, 0.5, "lowest probability a cell keeps")
          .Double("clamp_max", &C::clamp_max, "", 0.5, 0.999, "highest probability a cell keeps")
          .Double("max_range", &C::max_range_m, "m", 0.1, 1000.0,
                  "readings beyond are cut: free space up to here, no hit")
          .Double("no_return_free", &C::no_return_free_m, "m", 0.0, 1000.0,
                  "free space a no-return reading clears (0 = none)")
          .Double("margin", &C::margin_m, "m", 0.0, 100.0, "border added around the mapped area")
          .Double("occupied_thresh", &C::occupied_thresh, "", 0.0, 1.0,
                  "probability at or above which a cell is occupied")
          .Double("free_thresh", &C::free_thresh, "", 0.0, 1.0, "probability at or below which a cell is free")
          .Int("min_observations", &C::min_observations, "", 1, 65535, "updates a cell needs to be known")
          .Choice("output", &C::output, {"trinary", "percent"},
                  "trinary -1/0/100 by the thresholds, or percent occupancy of every known cell")
          .String("laser", &C::laser, "use only scans of this sensor (empty = all)");
  return table;
}

Status GridMapperConfig::Validate() const {
  if (free_thresh >= occupied_thresh) return InvalidArgument("free_thresh: must be below occupied_thresh");
  if (clamp_min >= clamp_max) return InvalidArgument("clamp_min: must be below clamp_max");
  return Status::Ok();
}

LogOddsModel GridMapperConfig::Model() const {
  return {prob_hit, prob_miss, clamp_min, clamp_max, max_range_m, no_return_free_m};
}

OccupancyThresholds GridMapperConfig::Thresholds() const {
  return {occupied_thresh, free_thresh, min_observations, output != "percent"};
}

Expected<GridMapResult> BuildGridMap(const LogSource& log, const Trajectory& T_map_base, const GridMapperConfig& config,
                                     const ProgressFn& progress) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "mapping"));
  const LogOddsModel model = config.Model();
  GridMapResult result;
  // Pass 1: the extent the poses at the scan stamps and their beams cover.
  Eigen::AlignedBox2d extent;
  {
    LS_ASSIGN_OR_RETURN(auto stream, log.Open());
    LS_RETURN_IF_ERROR(ForEachEvent<LaserScan>(*stream, [&](const LaserScan& scan) {
      const std::optional<Pose2> T = PoseOf(scan, T_map_base, config);
      if (!T) {
        ++result.scans_skipped;
        return;
      }
      ++result.scans_used;
      extent.extend(T->translation());
      if (auto box = LogOddsGrid::ScanBounds(scan, *T, model)) extent.extend(*box);
    }));
  }
  if (result.scans_used == 0) {
    return InvalidArgument("mapping: none of the log's " + std::to_string(result.scans_skipped) +
                           " laser scans has a pose in trajectory '" + T_map_base.name + "'" +
                           (config.laser.empty() ? "" : " (or is from laser '" + config.laser + "')"));
  }
  const double res = config.resolution_m;
  const Eigen::Vector2d lo = extent.min() - Eigen::Vector2d::Constant(config.margin_m);
  const Eigen::Vector2d hi = extent.max() + Eigen::Vector2d::Constant(config.margin_m);
  const Eigen::Vector2d origin = (lo / res).array().floor() * res;
  const Eigen::Vector2d cells = ((hi - origin) / res).array().ceil();
  if (!cells.allFinite() || cells.x() * cells.y() > kMaxCells) {
    std::ostringstream what;
    what << "mapping: the mapped area is " << (hi - lo).x() << " x " << (hi - lo).y() << " m, more than " << kMaxCells
         << " cells at resolution " << res << " m (check the poses or raise the resolution)";
    return InvalidArgument(what.str());
  }
  // Pass 2: every mapped scan into the grid, in log order.
  LogOddsGrid grid(static_cast<int>(cells.x()), static_cast<int>(cells.y()), res, origin, model);
  std::size_t i = 0;
  LS_ASSIGN_OR_RETURN(auto stream, log.Open());
  LS_RETURN_IF_ERROR(ForEachEvent<LaserScan>(*stream, [&](const LaserScan& scan) {
    const std::optional<Pose2> T = PoseOf(scan, T_map_base, config);
    if (!T) return;
    grid.Integrate(scan, *T);
    if ((i++ & 63) == 0) {
      ReportProgress(progress, static_cast<double>(i) / static_cast<double>(result.scans_used), "mapping");
    }
  }));
  ReportProgress(progress, 1.0, "mapping");
  result.grid = grid.ToOccupancyGrid(config.Thresholds());
  result.log_odds = std::move(grid);
  return result;
}

Expected<GridMapResult> BuildGridMap(const SensorLog& log, const Trajectory& T_map_base, const GridMapperConfig& config,
                                     const ProgressFn& progress) {
  // A source over the caller's log without owning it.
  const std::shared_ptr<const SensorLog> view(&log, [](const SensorLog*) {});
  return BuildGridMap(*InMemoryLogSource(view), T_map_base, config, progress);
}

}  // namespace locstudio
