#include "engine/mapping/slam/slam_config.h"

namespace locstudio {

const FieldTable<LoopClosureParams>& LoopClosureParams::Fields() {
  using C = LoopClosureParams;
  static const auto table =
      FieldTable<C>()
          .Int("every_n_nodes", &C::every_n_nodes, "", 1, 1000000, "search for loop closures at every n-th scan")
          .Double("max_distance", &C::max_distance_m, "m", 0.0, 1000.0,
                  "search a finished submap when one of its scans is this close in the current estimate")
          .Int("min_node_gap", &C::min_node_gap, "", 0, 1000000,
               "skip submaps whose newest scan is fewer scans back than this")
          .Int("max_submaps_per_node", &C::max_submaps_per_node, "", 1, 100000,
               "search at most this many of the near submaps (those with the nearest scans)")
          .Int("min_points", &C::min_points, "", 3, 100000, "scans with fewer valid points are not searched")
          .Int("max_points", &C::max_points, "", 0, 100000, "scan points a loop search uses, taken evenly (0 = all)")
          .Double("min_score", &C::min_score, "", 0.0, 1.0,
                  "accept a loop closure when the mean point likelihood reaches this")
          .Int("cached_grids", &C::cached_grids, "", 1, 10000, "submap match grids kept in memory")
          .Nested("search", &C::search)
          .Nested("refine", &C::refine);
  return table;
}

Status LoopClosureParams::Validate() const { return Status::Ok(); }

const FieldTable<SlamConfig>& SlamConfig::Fields() {
  using C = SlamConfig;
  static const auto table =
      FieldTable<C>()
          .Nested("front_end", &C::front_end)
          .Nested("loop", &C::loop)
          .Double("local_sigma_xy", &C::local_sigma_xy_m, "m", 1e-5, 100.0,
                  "standard deviation of a scan's position in its submap")
          .Double("local_sigma_yaw", &C::local_sigma_yaw_rad, "rad", 1e-6, 10.0,
                  "standard deviation of a scan's heading in its submap")
          .Double("loop_sigma_xy", &C::loop_sigma_xy_m, "m", 1e-5, 100.0,
                  "standard deviation of a loop closure's position")
          .Double("loop_sigma_yaw", &C::loop_sigma_yaw_rad, "rad", 1e-6, 10.0,
                  "standard deviation of a loop closure's heading")
          .Enum("robust_loss", &C::robust_loss,
                {{"huber", RobustLoss::kHuber}, {"cauchy", RobustLoss::kCauchy}, {"none", RobustLoss::kNone}},
                "robust loss on loop-closure edges")
          .Double("robust_loss_scale", &C::robust_loss_scale, "", 1e-3, 1e6,
                  "scale of the robust loss in whitened residual units (sigmas)")
          .Int("optimize_every", &C::optimize_every, "", 1, 1000000,
               "optimize the pose graph after this many new loop closures (and at the end)")
          .Int("max_iterations", &C::max_iterations, "", 1, 10000, "pose-graph solver iterations")
          .String("laser", &C::laser, "use only scans of this sensor (empty = all)");
  return table;
}

Status SlamConfig::Validate() const {
  if (loop.search.linear_window_m / front_end.submap.resolution_m > 200.0) {
    return InvalidArgument(
        "loop.search.linear_window: more than 200 cells each way; raise front_end.submap.resolution or shrink the "
        "window");
  }
  return Status::Ok();
}

}  // namespace locstudio
