#pragma once
// What one relocalization attempt did, step by step (engine/reloc/
// relocalizer.h): the record the explainer shows, kept with a run's result.
// Plain data, no vision or OpenCV types.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/time.h"
#include "engine/reloc/keyframe_clusters.h"
#include "engine/reloc/pose_judgement.h"
#include "engine/reloc/sparse_scan2map.h"

namespace locstudio {

// One retrieved keyframe.
struct RelocMatch {
  std::size_t keyframe = 0;  // index into the map's keyframes
  std::int64_t id = 0;       // the keyframe's id
  double distance = 0.0;     // d_rs, Eq. 1
  double d_nrs = 0.0;        // normalized similarity (pose_judgement.h)
  Pose2 pose;                // the keyframe's T_map_base
};

// A query frame's retrieval and clustering (Observe).
struct RelocObservation {
  Timestamp stamp = 0;
  std::vector<RelocMatch> top;            // best first
  double worst_distance = 0.0;            // the query's largest d_rs over the library
  std::vector<KeyframeCluster> clusters;  // this observation's k-means clusters, best centre first
  int new_clusters = 0;                   // of them, outside every tracked range
  // The best cluster's centre when the best clusters of
  // confirm_observations observations in a row each fell in the range of
  // the one before: a stable place hypothesis, else nullopt.
  std::optional<Pose2> stable_place;
  int stable_observations = 0;  // that run of observations so far
  // The query's grey-level standard deviation (0-255); below
  // RelocalizerConfig::min_image_std the frame is blind (a covered lens, a
  // dark room): nothing is retrieved and the stable-place run restarts.
  double image_std = 0.0;
  bool blind = false;
  double gist_ms = 0.0, retrieval_ms = 0.0, cluster_ms = 0.0;
};

// One cluster's candidate pose in an attempt.
struct RelocCandidate {
  std::size_t cluster = 0;   // index into the observation's clusters
  RelocMatch keyframe;       // its centre
  int pnp_matches = 0;       // step 1: ORB matches with a 3-D point (Sec. 5.3)
  int pnp_inliers = 0;       // RANSAC inliers
  bool pnp_refined = false;  // more than min_inliers: the PnP pose was used
  Pose2 rough;               // PnP's (refined) or the keyframe's pose
  Pose2 pose;                // after the LiDAR refinement
  Scan2MapScore scan;        // at `pose`
};

struct RelocAttempt {
  Timestamp stamp = 0;
  std::string trigger;  // why the caller attempted (its words)
  RelocObservation observation;
  std::vector<RelocCandidate> candidates;  // ranked by Scan2Map score, best first
  std::optional<Pose2> current;            // the pose judged against (none: the tracker was lost)
  std::optional<Scan2MapScore> current_scan;
  PoseJudgement judgement;  // of candidates[0]
  // candidates[0]'s keyframe d_rs over the best d_rs outside its cluster
  // (0: every retrieved keyframe is in its cluster): how distinct the view is.
  double view_ratio = 0.0;
  // candidates[0]'s pose slid along the scan's walls (the pinned-pose rule):
  // the beams it explains beyond the slid pose, the fewer of the two ways,
  // and the direction slid, in the map frame; nullopt when not tested (the
  // rule off, a recognized view, no walls).
  std::optional<int> slide_lost_beams;
  double slide_direction_rad = 0.0;
  bool accepted = false;
  Pose2 pose;                                                        // the accepted pose (candidates[0].pose)
  std::string reason;                                                // why accepted or refused, in words
  double orb_ms = 0.0, pnp_ms = 0.0, scan_ms = 0.0, total_ms = 0.0;  // total: Observe's share included
};

}  // namespace locstudio
