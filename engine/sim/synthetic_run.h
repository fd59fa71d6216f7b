#pragma once
// A synthetic localization run: a robot driving laps of a rectangular
// corridor loop (ground truth), an estimate of it that drifts like dead
// reckoning and is pulled back by periodic corrections (as a localizer would
// be), and pre-surveyed ground-truth points along the loop. Deterministic for
// a seed. Used as the embedded default example and in tests.

#include <cstdint>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

struct SyntheticRunConfig {
  double duration_s = 120.0;
  double rate_hz = 10.0;
  double speed_mps = 0.8;
  double loop_width_m = 20.0;
  double loop_height_m = 8.0;
  double drift_translation_sigma = 0.02;    // per sqrt(metre), fraction of distance
  double drift_rotation_sigma_rad = 0.004;  // per sqrt(metre)
  double correction_interval_s = 10.0;      // estimate snaps back toward truth this often; 0 = never
  double correction_gain = 0.8;             // fraction of the error removed at a correction
  int gt_points = 8;
  int seed = 1;

  static const FieldTable<SyntheticRunConfig>& Fields();
  Status Validate() const;
};

struct SyntheticRun {
  Trajectory ground_truth;
  Trajectory estimate;
  std::vector<GroundTruthPoint> gt_points;
};

SyntheticRun MakeSyntheticRun(const SyntheticRunConfig& config);

}  // namespace locstudio
