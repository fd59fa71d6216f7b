#pragma once
// What one call of a particle filter's Update() did, for diagnostics.

#include <limits>

namespace locstudio {

struct FilterUpdate {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  bool updated = false;  // the motion + measurement update ran (motion threshold passed)
  bool resampled = false;
  bool reset = false;        // random-particle injection (AMCL) or expansion reset (EMCL2)
  int sensor_resets = 0;     // EMCL2: particles dragged back from walls this update
  int particles = 0;         // after the update (AMCL: after KLD resampling)
  int weighed = 0;           // particles weighed this update: the set `ess` is taken over
  int beams = 0;             // usable beams of the scan
  double ess = kNaN;         // effective sample size after weighting, before resampling
  double emcl_alpha = kNaN;  // EMCL2's reset statistic
};

}  // namespace locstudio
