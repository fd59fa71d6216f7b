#pragma once
// Occupancy grid mapping from known poses: every laser scan of a log is
// integrated into a LogOddsGrid (log_odds_grid.h: Probabilistic Robotics,
// Table 9.1) at the pose of the base interpolated from a trajectory at the
// scan's stamp (e.g. the SLAM-corrected poses of a CARMEN "-corrected" log,
// engine/io/format.h GroundTruthTrajectory). The grid's extent is the box of
// all laser origins and updated cells plus a margin.

#include <cstddef>
#include <string>

#include "engine/core/config.h"
#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/mapping/log_odds_grid.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sensors/sensor_stream.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct GridMapperConfig {
  double resolution_m = 0.05;
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  // Readings beyond max_range_m are cut there (free space up to it, no hit).
  double max_range_m = 30.0;
  // No-return readings (>= the scan's range_max) clear free space up to this
  // length (capped at max_range_m); 0 leaves the cells they cross untouched.
  double no_return_free_m = 0.0;
  double margin_m = 1.0;           // added around the mapped area on each side
  double occupied_thresh = 0.65;   // p >= this -> occupied (map_server's occupied_thresh)
  double free_thresh = 0.196;      // p <= this -> free (map_server's free_thresh)
  int min_observations = 1;        // cells updated fewer times stay unknown
  std::string output = "trinary";  // "trinary" (-1/0/100) or "percent" (round(100 p))
  std::string laser;               // only scans of this sensor ("front"); empty = every laser

  static const FieldTable<GridMapperConfig>& Fields();
  Status Validate() const;

  LogOddsModel Model() const;
  OccupancyThresholds Thresholds() const;
};

struct GridMapResult {
  OccupancyGrid grid;
  LogOddsGrid log_odds;  // the layer the grid was thresholded from
  std::size_t scans_used = 0;
  std::size_t scans_skipped = 0;  // no pose at the stamp, or another laser
};

// Errors: invalid config (naming the field), no scan with a pose, an extent
// larger than 2e8 cells (naming the size and resolution).
// Two passes over the log (the extent, then the scans), so a streamed log
// is never held.
Expected<GridMapResult> BuildGridMap(const LogSource& log, const Trajectory& T_map_base, const GridMapperConfig& config,
                                     const ProgressFn& progress = {});
Expected<GridMapResult> BuildGridMap(const SensorLog& log, const Trajectory& T_map_base, const GridMapperConfig& config,
                                     const ProgressFn& progress = {});

}  // namespace locstudio
