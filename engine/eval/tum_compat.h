#pragma once
// Internal to engine/eval: the small numeric habits of the TUM benchmark
// scripts (associate.py, evaluate_ate.py, evaluate_rpe.py) that decide which
// poses get paired, so that our pair selection is the reference's to the
// last pair:
//  * stamps are Python floats, i.e. the decimal text rounded to a double,
//    and differences are taken in doubles (an estimate exactly midway
//    between two ground-truth stamps goes to whichever side the rounding
//    favours);
//  * trajectories are dicts keyed by stamp: of several poses with the same
//    stamp the last one counts.

#include <cstddef>
#include <vector>

#include "engine/core/time.h"
#include "engine/core/trajectory.h"

namespace locstudio::tum_compat {

// The stamp in seconds as the double nearest to its exact decimal value.
double Seconds(Timestamp stamp);
std::vector<double> Seconds(const Trajectory& trajectory);

// Keeps, of each run of equal stamps, the last pose.
Trajectory LastPosePerStamp(const Trajectory& trajectory);

// evaluate_rpe.py's find_closest_index: binary search for t in sorted
// values, keeping the first visited element that is strictly closer than
// the best so far (starting from element 0). Requires non-empty values.
std::size_t FindClosestIndex(const std::vector<double>& sorted, double t);

}  // namespace locstudio::tum_compat
