#pragma once
// The spatial error heat map of a run: where on the map the estimate was
// off. Each estimated pose is paired with a ground-truth pose by stamp, as
// the evaluation pairs them (association.h: associate.py's greedy
// matching), its planar position error |est_xy - gt_xy| is taken in the
// map frame, and the error lands in the square bin of the map the robot
// really was in (the ground-truth position). A bin holds the mean and the
// largest error of its pairs; `statistic` picks which one the heat map
// shows.
//
// Choices (the VACF paper reports errors only at surveyed points, Eq. 7):
//  * no alignment: a localizer runs in the map's frame, and the heat map is
//    about where on that map it failed, so the raw map-frame error is shown
//    (the ATE's aligned error would move blame between places);
//  * bins are aligned with the map grid (T_map_bins is the grid's origin,
//    bin (0, 0) its lower-left corner) but coarser, `bin` metres a side;
//  * only the bins the robot passed exist (the others have no data).

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/eval/association.h"

namespace locstudio {

struct ErrorMapConfig {
  double bin_m = 0.5;              // side of a heat-map bin
  std::string statistic = "mean";  // mean | max: the per-bin figure the heat map colours
  // The error the colour ramp's top (dark red) stands for; larger ones
  // saturate. 0: the largest bin's value, but at least 0.1 m (so that a run
  // a few centimetres off does not look all red).
  double ramp_max_m = 0.0;
  // The report's runs with a heat map: best (the lowest ATE RMSE, as
  // error_map.png) or all (also error_map_<run>.png for each other run).
  std::string runs = "best";

  static const FieldTable<ErrorMapConfig>& Fields();
  Status Validate() const;
};

struct ErrorMapBin {
  int ix = 0, iy = 0;     // bin index along the bins' x and y axes
  std::size_t count = 0;  // pose pairs in the bin
  double mean_m = 0.0;
  double max_m = 0.0;
  double value_m = 0.0;  // mean_m or max_m, as the config's statistic says
};

struct ErrorMap {
  Pose2 T_map_bins;  // lower-left corner of bin (0, 0)
  double bin_m = 0.5;
  std::string statistic = "mean";
  std::vector<ErrorMapBin> bins;  // sorted by (iy, ix)
  std::size_t pairs = 0;          // associated pose pairs binned
  double max_value_m = 0.0;       // largest value_m over the bins
  double ramp_max_m = 0.1;        // the value the colour ramp's top stands for (config.ramp_max_m resolved)

  // The bin containing a map-frame point; null when the robot never was there.
  const ErrorMapBin* BinAt(const Eigen::Vector2d& p_map) const;
  Eigen::Vector2d BinCenter(const ErrorMapBin& bin) const;
};

// An error when no estimated pose pairs with a ground-truth pose.
Expected<ErrorMap> ComputeErrorMap(const Trajectory& gt, const Trajectory& est, const Pose2& T_map_bins,
                                   const ErrorMapConfig& config, const AssociationConfig& association);

}  // namespace locstudio
