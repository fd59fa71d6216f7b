#pragma once
// The relocalizing MCL pipelines "mcl_reloc", "amcl_reloc" and
// "emcl2_reloc" (Chen et al., "A Study of Sensor-Fusion Mechanism for
// Mobile Robot Global Localization", Secs. 5-6, Fig. 4): a filter of the MCL
// family tracks on the LiDAR as usual; the camera's frames are queried
// against the hybrid map's keyframe library (engine/reloc/relocalizer.h);
// when the trigger below fires, a relocalization is attempted, and an
// accepted pose re-initializes the filter around it (a Gaussian cloud of
// reinit_sigma / reinit_sigma_yaw; the filter's reset_count particles).
//
// The cloud follows the evidence (our choice; the paper hands the pose to
// "the LiDAR-based localization" without a spread): around a recognized
// view's pose (the relocalizer's recognized-view rule, a PnP pose searched
// by the LiDAR at its fine level) it is reinit_recognized_sigma /
// reinit_recognized_sigma_yaw, 0.05 m and 0.03 rad. Such poses were off by
// 0.010 m (median, 537 PnP poses with 40 inliers or more over three kidnap
// projects); a 0.15 m cloud around them throws that away, and along the
// dynamic corridor, with people in the scan and only the walls to hold it
// across, a cloud accepted 0.02 m off drifted 0.2-0.48 m along the
// corridor within 0.4 s (seed 17), where a 0.05 m one held 0.02-0.06 m off.
// A pose the camera only retrieved (the keyframe's, searched by the LiDAR
// over its grid) keeps the wider cloud: it can be a keyframe's spacing off.
//
// The trigger (Sec. 6's supervision of the localization status; what it
// reads is our choice, from the filter's own health signals):
//  * lost: the filter's particle spread is above max_spread_m, or the mean
//    sparse Scan2Map score of the scan at the estimate (Eq. 4 per checked
//    beam, the measure the attempts rank by) has stayed below min_scan_fit
//    for lost_scans scans in a row, or EMCL2's alpha is below
//    min_emcl_alpha (when > 0), or the run started without a pose. An
//    attempt while lost has no current pose to judge against (Sec. 6.3).
//  * disagreeing: the retrieval's stable place (a keyframe cluster
//    confirmed confirm_observations query frames in a row: the motion
//    continuity of Sec. 6, first strategy) lies farther than disagree_m
//    from the estimate. This is how a filter that converged on a
//    look-alike place (a symmetric office, where the LiDAR alone cannot
//    tell rooms apart) is caught; the attempt is judged against the
//    current pose by Eq. 5.
// Query frames are taken at most every query_interval_s, attempts at most
// every attempt_interval_s. After an accepted relocalization the filter
// is left hold_s to converge before the trigger looks again.

#include <functional>
#include <memory>
#include <string>

#include "engine/core/config.h"
#include "engine/pipeline/registry.h"
#include "engine/reloc/relocalizer.h"

namespace locstudio {

struct RelocTriggerConfig {
  double max_spread_m = 1.0;          // lost: the particle cloud is wider than this
  double min_scan_fit = 0.35;         // lost: the scan's mean Scan2Map score at the estimate below this ...
  int lost_scans = 3;                 // ... for this many scans in a row
  double min_emcl_alpha = 0.0;        // lost: EMCL2's alpha below this (0: not used)
  double disagree_m = 1.0;            // a stable visual place this far from the estimate triggers a judged attempt
  double query_interval_s = 0.2;      // camera frames queried at most this often
  double attempt_interval_s = 0.2;    // attempts at most this often
  double hold_s = 1.0;                // after an accepted relocalization, no trigger for this long
  double reinit_sigma_m = 0.15;       // the re-initialization's position sigma
  double reinit_sigma_yaw_rad = 0.1;  // and heading sigma
  double reinit_recognized_sigma_m = 0.05;        // the same around a recognized view's pose (the header)
  double reinit_recognized_sigma_yaw_rad = 0.03;  // and its heading sigma
  std::string camera_sensor = "camera";           // extrinsics entry of the camera

  static const FieldTable<RelocTriggerConfig>& Fields();
  Status Validate() const;
};

struct RelocPipelineConfig {
  RelocTriggerConfig trigger;
  RelocalizerConfig relocalizer;

  static const FieldTable<RelocPipelineConfig>& Fields();
  Status Validate() const { return Status::Ok(); }
};

// `name`: the registry name (mcl_reloc); `base`: makes the tracking
// filter's factory (whose section, e.g. "mcl", is part of the parameters).
LocalizerEntry RelocEntry(const std::string& name, const std::string& description,
                          std::function<std::unique_ptr<LocalizerFactory>()> base);

}  // namespace locstudio
