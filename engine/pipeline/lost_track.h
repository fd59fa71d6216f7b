#pragma once
// Lost-track detection: the stretches of a run where a localizer's health
// says it no longer knows where it is, found without the ground truth.
//
// Per laser scan with an estimate, two signals:
//  1. map agreement: the share of the scan's returns whose endpoint, placed
//     at the estimated pose, lies within agreement_tolerance_m of an
//     occupied map cell (the likelihood field's distance, Probabilistic
//     Robotics Table 6.3, thresholded). A tracking filter keeps it high on
//     a map built from the same environment (0.8-1.0 on the corrected
//     CARMEN logs); an estimate that sits in the wrong place puts the
//     walls of the scan in open space and the share falls (below 0.3 once
//     it is off by more than a corridor's width). We use it rather than a
//     filter's own likelihood because it has one scale for every localizer
//     (MCL's, AMCL's and EMCL2's weights are differently normalized and
//     LiDAR odometry has none) and does not depend on the beam count.
//  2. particle spread (StepDiagnostics::spread_m, where the localizer has
//     one): a cloud wider than max_spread_m does not hold one pose, even
//     where its mean happens to agree with the map (a diffused cloud's
//     mean in a corridor does).
// The effective sample size is not used: it says how unequal the weights
// are, not whether the pose is right; a filter that is confidently wrong
// has as peaked a set of weights as one that is right.
//
// A scan is lost when its agreement (the median over window_scans scans
// centred on it, so that one cluttered scan does not count) is below
// min_agreement, or below relative_agreement times the run's median
// agreement, or when its spread is above max_spread_m. The relative test is
// for logs whose maps fit their scans well: on seattle, AMCL tracks with
// agreement >= 0.98 at 95 % of its scans and slides 1-2 m along a corridor
// at 0.5-0.85; on fhw it tracks at 0.61 and above at 95 % of the scans (its
// map misses clutter). 0.75 with a 5-scan window flags 59 s of seattle
// (outside them its ATE is 0.17 m, 0.43 m over the whole run) and 150 s of
// fhw's 2007 s, where its scans fit the map badly although it is within
// 0.3 m; 0.8 would flag all of seattle's slide and twice as much of fhw.
// The run's median stands for its typical fit; a run lost at most of its
// scans is caught by the absolute floor.
// Consecutive lost scans form one stretch, and so do lost scans with
// healthy ones between them for less than max_gap_s (a lucky scan does not
// end it); stretches shorter than min_duration_s are dropped (a doorway, a
// crowd passing). When the stretches cover at least whole_run_share of the
// run, the whole run is lost: its parameters do not suit the log.
// Logs without time (all stamps equal) have no durations: then only the
// whole-run verdict is given, from the share of lost scans.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/pipeline/localizer.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sensors/sensor_stream.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct LostTrackConfig {
  double agreement_tolerance_m = 0.3;  // m: endpoint-to-obstacle distance that counts as agreeing
  double min_agreement = 0.5;          // below: the scan does not fit the map at the estimate
  double relative_agreement = 0.75;    // below this times the run's median agreement: lost too
  int window_scans = 5;                // the agreement tested is the median over this many scans
  double max_spread_m = 2.0;           // m: above: the particle cloud holds no single pose
  double min_duration_s = 2.0;         // s: shorter stretches are not reported
  double max_gap_s = 1.0;              // s: healthy gaps shorter than this do not end a stretch
  double whole_run_share = 0.8;        // lost for at least this share of the run: the run is lost

  static const FieldTable<LostTrackConfig>& Fields();
  Status Validate() const;
};

struct LostStretch {
  Timestamp start = 0;  // the first lost scan
  Timestamp end = 0;    // the last lost scan
  double duration_s() const { return StampToSeconds(end - start); }
};

struct LostTrackResult {
  std::vector<LostStretch> stretches;
  double lost_s = 0.0;           // summed duration of the stretches
  double run_s = 0.0;            // from the first to the last estimate
  double lost_scan_share = 0.0;  // share of the scans with an estimate that are lost
  bool whole_run_lost = false;
  // The pipeline corrects itself against the map (MCL, AMCL, EMCL2); false
  // for odometry (LiDAR, visual), which drifts off it: the summary's advice.
  bool map_corrected = true;
  Timestamp log_start = 0;  // the times below are printed from here
  // Per scan with an estimate, in trajectory order: the map agreement.
  std::vector<double> agreement;
};

// The per-scan agreement of `trajectory` (one pose per laser scan of `log`,
// as RunLocalizer makes it) with `map`, and the lost stretches from it and
// `diagnostics` (one per laser scan processed, same order as the poses).
// One pass over `stream` (from the log's start); its read errors are the result's.
Expected<LostTrackResult> DetectLostTrack(SensorStream& stream, const OccupancyGrid& map, const Trajectory& trajectory,
                                          const std::vector<StepDiagnostics>& diagnostics,
                                          const LostTrackConfig& config);
LostTrackResult DetectLostTrack(const SensorLog& log, const OccupancyGrid& map, const Trajectory& trajectory,
                                const std::vector<StepDiagnostics>& diagnostics, const LostTrackConfig& config);

// Copies the per-scan agreement and the lost flag into the diagnostics rows
// of the same stamps.
void AnnotateDiagnostics(const LostTrackResult& result, const Trajectory& trajectory,
                         std::vector<StepDiagnostics>* diagnostics);

// "amcl: track lost 111.2-119.0 s (7.8 s)" lines (seconds from the log's
// start), "amcl: track held" when none, and the advice when the whole run
// is lost.
std::vector<std::string> LostTrackSummary(const std::string& pipeline, const LostTrackResult& result);

// start_s,end_s,duration_s (from the log's start), one stretch a line.
std::string LostTrackCsv(const LostTrackResult& result);

}  // namespace locstudio
