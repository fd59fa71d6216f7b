#pragma once
// Global relocalization from the hybrid map (Chen et al., "A Study of
// Sensor-Fusion Mechanism for Mobile Robot Global Localization", Secs. 5-6,
// Fig. 4): the camera finds the place in the keyframe library, the LiDAR
// confirms it, and the pose-update judgement decides whether the tracker
// starts again from there.
//
// Two calls, as the paper's flow has two rates:
//
//  Observe (every query frame): the frame's GIST (Sec. 5.1), its L2
//  distance to every keyframe (Eq. 1, p = 2) and the top_n candidates; the
//  candidates clustered by k-means over their poses (Sec. 6.1) and merged
//  into the tracked clusters (Eq. 2's range; a new cluster only when a
//  centre falls outside every tracked range). When the best cluster of
//  confirm_observations observations in a row each fell within the range
//  of the one before, its place is a stable hypothesis: the first strategy
//  of Sec. 6 ("R_t predicts R_{t+1}"), which keeps one false retrieval from
//  moving the robot.
//
//  Attempt (when the caller's trigger asks): for each cluster of the last
//  observation, best first,
//   1. the centre keyframe's pose, refined against the query by ORB matches
//      and RANSAC PnP on the keyframe's 3-D points (Sec. 5.3, used with more
//      than 12 inliers);
//   2. the pose refined by the LiDAR (our choice, where the paper leaves the
//      rough pose to "the LiDAR-based localization"): the best sparse
//      Scan2Map score (Eq. 4) over a small grid of poses around it, so that
//      clusters are ranked by how well the scan fits near them, not by how
//      close the keyframe happened to be taken to the query. A recognized
//      view (the recognized-view rule below) keeps that score as its
//      place's evidence, but its pose is its PnP pose searched at the fine
//      level only (half the steps, within one configured step): the PnP pose
//      is better than the coarse grid's. Over the kidnap projects' PnP poses
//      with 40 inliers or more (537, seeds 1-3 of the office, static and
//      dynamic corridor kidnaps), the PnP pose was off by 0.010 m (median)
//      and the fully searched one worse by more than 0.1 m in 29: along a
//      corridor with people in the scan the grid slid it 0.3 m along the
//      walls, and two accepted poses in the dynamic corridor (seeds 8, 10)
//      went from 0.01 m off to 0.30-0.35 m off. The score is not the fine
//      level's: Eq. 4 falls off within centimetres (a cell's hit radius at
//      the end of an 8 m beam is a third of a degree), so a pose searched
//      near its start is not comparable with one searched over the grid.
//      Ranked by the fine level's score, a true recognized candidate (215
//      inliers, its PnP pose 0.22 m off) fitted at 0.87 against 0.98 for a
//      180-degree-turned look-alike room, and the clear margin took the
//      look-alike, 11 m off (office-kidnap, seed 13); in bench_reloc true
//      candidates 0.02 m off fitted at 0.66-0.86 unsearched;
//   3. the clusters re-ranked by that score (Sec. 6.2); the best one is
//      the relocalization when its mean score (the sum of Eq. 4 over the
//      checked beams) reaches min_scan_score. Our tie rule: candidates
//      whose mean score is within tie_margin of the best are ranked among
//      themselves by their keyframe's d_nrs (the camera decides where the
//      LiDAR cannot): two look-alike rooms of the office fit a scan at 1.00
//      both, and by Scan2Map alone a lost tracker was put 16 m away in 1 of
//      40 attempts (tests/pipeline/reloc_accuracy_test.cpp, a drive with
//      its own sensor noise over the tour's office);
//   4. the pose-update judgement (Sec. 6.3, Eq. 5) against the current
//      pose with the chosen keyframe's d_nrs; the caller passes no current
//      pose when its tracker is lost (then there is nothing to judge), and
//      when there is one the candidate must also fit the scan at least as
//      well as the current pose, less score_tolerance (a place the LiDAR
//      cannot tell from the current one, a look-alike room, may be taken
//      on the camera's word, one that fits worse may not).
//      Our addition: when the scan fits the candidate clearly better than
//      the current pose (by clear_margin, and at clear_min_score at least,
//      as at a true pose) and d_nrs is above l_nrs, the current pose is
//      taken as lost and Eq. 5's distance test is not applied. A filter that converged on a
//      look-alike room fits its scan there at 0.86-0.90 against 1.0 at the
//      true place (office-kidnap), which is no loss by the trigger's
//      absolute floor; Eq. 5 alone then waits for a near-identical view
//      before it allows a 10-16 m move (d_nrs >= 0.97), 2 s and more after
//      the kidnap. Where the LiDAR cannot tell the places apart (a
//      corridor), the margin is not met and Eq. 5 judges as before. Without
//      the floor, a wrong room fitting at 0.92 against 0.83 was taken
//      (office-kidnap, seed 3).
//
// The ambiguous-jump rule (our addition): a candidate more than
// ambiguous_jump_m from a current pose that the scan fits at
// min_scan_score or better, and that the scan does not fit clearly better
// (the clear_margin path above), is a move the LiDAR cannot judge; Eq. 5
// would take it on d_nrs alone, and along a featureless corridor every
// keyframe of a blank wall has d_nrs 0.95 while the map's diagonal makes
// T_pose 25-36 m (long-featureless-corridor-kidnap: 378 of 538 accepted
// attempts wrong, jumps of 20-29 m with the scan at 1.00 at both ends). It
// is refused unless the view singles the place out: the chosen keyframe's
// d_rs at most distinct_ratio of the best d_rs among the retrieved
// keyframes outside its cluster (a ratio test after Lowe's, on whole-image
// GIST; 0 when all retrieved keyframes are in its cluster). True kidnap
// recoveries along the textured static corridor have ratios 0.08-0.6; the
// featureless corridor's wrong jumps 0.63-0.99.
//
// The persistence rule (our addition, the first strategy of Sec. 6, "R_t
// predicts R_{t+1}", applied to the judgement): a candidate refused by
// Eq. 5's distance test counts when the scan fits it better than the
// current pose by persist_margin; persist_attempts counted attempts in a
// row, each candidate within persist_radius_m of the one before, accept
// it. After the static corridor's 71 m kidnap the scan fits the true place
// at 0.95-0.98 against 0.86-0.93 at the filter's, short of clear_margin,
// and Eq. 5 refused 25 attempts over 5 s before one came through. Where the
// scan fits both alike (a featureless corridor) nothing counts.
//
// The recognized-view rule (our addition, after Sec. 5.3 and Fig. 14,
// where "more than 12 inlier correspondences are detected and the frame is
// recognized as the referenced frame"): a candidate whose PnP refinement
// against its keyframe's 3-D points has recognize_inliers RANSAC inliers or
// more is the keyframe's place, seen again. It is accepted when the scan
// fits it at min_scan_score and at least as well as the current pose,
// before l_nrs and Eq. 5 are consulted: people in the view raise the whole
// image's GIST distance (d_nrs 0.3-0.7 at the true place along the dynamic
// corridor, where l_nrs is 0.7), while the local features on the walls
// around them still match. In step 3 a recognized candidate the scan fits
// within score_tolerance of the best is ranked first. The threshold is
// 40, not the paper's 12: over seeds 1-3 of the office, static and dynamic
// corridor kidnap projects, candidates more than 2 m from the true pose
// had at most 22 inliers (9 of 1 216 more than 12), the true place's
// candidates 30 or more in 502 of 527.
//
// The rival-place rule (our addition): a candidate is refused when another
// candidate more than ambiguous_jump_m away fits the scan within
// tie_margin of it and the view is not distinct (distinct_ratio): the scan
// cannot choose between the places and the camera does not either. It
// comes before the clear-margin acceptance, whose "the current pose fits
// badly" says the tracker is lost but not where it is: along the long
// featureless corridor the three candidates 20 and 41 m apart all fit at
// 1.00 against 0.88 at a lost filter's pose, and the clear margin took a
// place 20 m off on seeds 1 and 2 (view ratio 0.95, 0.99).
//
// The same-place rule (our addition): a candidate whose view is not
// recognized, with the current pose within its cluster's range (Eq. 2) and
// the scan fitting the current pose as well (within tie_margin), is
// refused: the camera places the robot where the tracker has it, to its
// own resolution, and the LiDAR sees no difference, so a move would only
// trade the tracker's pose for a keyframe's. Near the featureless
// corridor's end, moves of 1.15-1.27 m from a pose 0.1-0.3 m off to one
// 0.8-1.3 m off were taken this way (seeds 1 and 3).
//
// The pinned-pose rule (our addition): a candidate whose view is not
// recognized is refused when its pose slid pin_shift_m along the scan's
// walls, either way, explains fewer than pin_min_beams beams less than the
// pose itself: the LiDAR cannot place the robot along them, so the pose
// there is the keyframe's, which can be a keyframe's spacing off (0.64 m in
// the corridors), however right the place. The walls' direction is the
// principal axis of the structure tensor of the segments between
// neighbouring beam endpoints. The beams are counted densely (every beam
// with a return, Eq. 4's hit test): Eq. 4's own schedule checks open space
// at s_LiDAR only, so the beams a slid pose loses on a corridor's far end
// barely move its mean: in the featureless corridor, with the end in the
// LiDAR's range, the pose placed on it scored 541 by Eq. 4 and the poses
// off it 525, both at a mean of 1.00; the slid pose lost 13 beams.
// Along the long featureless corridor every candidate fits at 1.00: 11 of
// 80 accepted poses there were outside the 0.3 m tolerance without the rule (20 seeds,
// with and without covers), each on the camera's word alone, and none of
// 80 with it, the robot then placed once the corridor's end came within
// the LiDAR's range (first kidnap recovered 13.5-16.1 s after it instead of
// 8.5-13.3 s). A recognized view's PnP pose is pinned by the camera (0.01 m
// off at 40 inliers and more) and the rule leaves it; the textured kidnap
// projects did not change. It comes before l_nrs and refuses also for a
// lost tracker, whose filter then goes on from where it is until the scan
// pins a place; a refused unpinned pose never counts for persistence.
//
// A blind query frame (grey-level std below min_image_std: a covered
// lens, a dark room) retrieves nothing: its GIST matches whatever keyframe
// is darkest, and with the camera covered while the robot was carried
// (office-kidnap-covered, 20 seeds) 18 of 80 accepted relocalizations were
// wrong before this rule. Our choice; the paper does not cover the camera.
//
// Every step is recorded in a RelocAttempt (the explainer's data) with its
// time.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/reloc/keyframe_clusters.h"
#include "engine/reloc/pose_judgement.h"
#include "engine/reloc/reloc_attempt.h"
#include "engine/reloc/sparse_scan2map.h"
#include "engine/sensors/sensor_types.h"
#include "engine/vision/gist.h"
#include "engine/vision/keyframe_builder.h"
#include "engine/vision/keyframe_pnp.h"
#include "maps/hybrid_map.h"

namespace locstudio {

class GistIndex;

// The LiDAR refinement of step 2: poses x, y within +-linear_window_m by
// linear_step_m and yaw within +-angular_window_rad by angular_step_rad,
// then once more at half the steps within one step of the best.
struct RelocScanSearchConfig {
  double linear_window_m = 0.3;
  double linear_step_m = 0.1;
  double angular_window_rad = 0.14;  // 8 degrees
  double angular_step_rad = 0.07;    // 4 degrees

  static const FieldTable<RelocScanSearchConfig>& Fields();
  Status Validate() const;
};

struct RelocalizerConfig {
  int top_n = 10;                 // n of Sec. 6.1: candidates retrieved per query
  int confirm_observations = 3;   // best clusters this many observations in a row in range: a stable place
  double min_scan_score = 0.5;    // the chosen pose's mean Scan2Map score (Eq. 4 per checked beam) at least
  double score_tolerance = 0.05;  // with a current pose, the candidate's mean score at least its less this
  double clear_margin = 0.08;     // the candidate's mean score this much above the current pose's: no Eq. 5
  double clear_min_score = 0.95;  // ... and at least this
  double tie_margin = 0.02;       // candidates this close to the best mean score: ranked by d_nrs
  double min_image_std = 5.0;     // query frames with a smaller grey-level std are blind (not retrieved)
  double ambiguous_jump_m = 1.0;  // the ambiguous-jump rule (header) applies to moves longer than this
  double distinct_ratio = 0.6;    // ... and passes a view whose d_rs ratio to the next place is at most this
  int persist_attempts = 5;       // the persistence rule (header): attempts in a row (0: off)
  double persist_margin = 0.02;   // ... each with the candidate's mean score this much above the current pose's
  double persist_radius_m = 0.5;  // ... and its pose this close to the one of the attempt before
  int recognize_inliers = 40;     // the recognized-view rule (header): PnP inliers at least (0: off)
  double pin_shift_m = 0.3;       // the pinned-pose rule (header): the slide along the walls (0: off)
  int pin_min_beams = 5;          // ... pins the pose when it explains this many beams fewer either way
  int orb_features = 500;         // ORB keypoints of the query (as the keyframes')
  KeyframeClusterConfig clusters;
  SparseScan2MapConfig scan2map;
  RelocScanSearchConfig search;
  KeyframePnpConfig pnp;
  PoseJudgementConfig judgement;
  GistConfig gist;

  static const FieldTable<RelocalizerConfig>& Fields();
  Status Validate() const;
};

// The chosen candidate's keyframe d_rs over the best d_rs among the
// observation's retrieved keyframes outside its cluster; 0 when every one
// is in its cluster (the ambiguous-jump rule's ratio test).
double RelocViewRatio(const RelocObservation& observation, const RelocCandidate& candidate);

// What step 4 judges the best candidate on.
struct RelocEvidence {
  double best_fit = 0.0;              // its mean Scan2Map score
  double d_nrs = 0.0;                 // its keyframe's normalized similarity
  std::optional<double> current_fit;  // the current pose's mean score; nullopt: the tracker is lost
  PoseJudgement judgement;            // Eq. 5's, against the current pose
  double view_ratio = 0.0;            // RelocViewRatio
  int pnp_inliers = 0;                // its PnP refinement's RANSAC inliers
  // The best mean score among the other candidates more than
  // ambiguous_jump_m from it (nullopt: none).
  std::optional<double> rival_fit;
  double place_range_m = 0.0;  // its cluster's range (Eq. 2)
  // The beams its pose explains beyond its pose slid pin_shift_m along the
  // scan's walls, the fewer of the two ways (the pinned-pose rule; nullopt:
  // not tested).
  std::optional<int> slide_lost_beams;
};

// Step 4's verdict on the best candidate from its numbers alone. In order:
// min_scan_score; score_tolerance against the current pose; the
// recognized-view acceptance; the pinned-pose rule; l_nrs; the same-place rule; the rival-place
// rule; the clear-margin acceptance; the ambiguous-jump rule; Eq. 5's distance test.
// The reason says which decided, with the numbers.
struct RelocVerdict {
  bool accepted = false;
  std::string reason;
};
RelocVerdict DecideRelocalization(const RelocalizerConfig& config, const RelocEvidence& evidence);

// The recognized-view rule's test (header): the candidate's PnP inliers
// reach recognize_inliers (and the rule is on).
bool RelocRecognized(const RelocalizerConfig& config, int pnp_inliers);

// The pinned-pose rule's test (header): the view is not recognized and the
// slid pose explains fewer than pin_min_beams beams less (and the rule is
// on).
bool RelocUnpinned(const RelocalizerConfig& config, const RelocEvidence& evidence);

// The direction of the walls a scan sees, in the base frame (radians in
// [0, pi)): the principal axis of the structure tensor of the segments
// between neighbouring returns at most 0.5 m apart (each weighted by its
// length, which evens out a rasterized wall's steps); nullopt when no two
// neighbouring beams return.
std::optional<double> ScanWallDirection(const LaserScan& scan);

// The persistence rule's count (header): Step(counts, pose, stamp) after
// each attempt; true when this attempt completes persist_attempts counted
// attempts in a row (each within persist_radius_m of the one before and
// at most 1 s after it), which also restarts the count. An attempt that
// does not count restarts it too.
class RelocPersistence {
 public:
  bool Step(bool counts, const Pose2& pose, Timestamp stamp, const RelocalizerConfig& config);
  int count() const { return count_; }
  void Reset() { last_.reset(), count_ = 0; }

 private:
  std::optional<Pose2> last_;
  Timestamp stamp_ = 0;
  int count_ = 0;
};

class Relocalizer {
 public:
  // Errors: an invalid config (naming relocalization.<field>), a map without
  // keyframes or without the localization grid.
  static Expected<std::unique_ptr<Relocalizer>> Create(std::shared_ptr<const HybridMap> map,
                                                       std::shared_ptr<const OccupancyGrid> grid,
                                                       const RelocalizerConfig& config);
  ~Relocalizer();

  // Retrieval and clustering of one colour frame; errors for an image GIST
  // cannot take (not 8-bit RGB).
  Expected<RelocObservation> Observe(const Image& rgb, Timestamp stamp);
  // Steps 1-4 on `observation` (the last Observe's), the same frame's colour
  // image, the camera, and the latest scan. `current`: the tracker's pose,
  // null when it is lost.
  RelocAttempt Attempt(const RelocObservation& observation, const Image& rgb, const CameraInfo& camera,
                       const Pose3& T_base_camera, const LaserScan& scan, const Pose2* current,
                       const std::string& trigger);

  // The mean sparse Scan2Map score of `scan` at `pose` (for the caller's
  // health check, the same measure the attempt ranks by).
  double ScanFit(const LaserScan& scan, const Pose2& pose) const;
  // Step 2 alone: the pose of the best mean Scan2Map score on the search
  // grid around `rough` (with its score in *best), from first_level (0: the
  // configured grid, then its half steps; 1: the half steps alone); public
  // for the benchmark.
  Pose2 RefineByScan(const LaserScan& scan, const Pose2& rough, int first_level, Scan2MapScore* best) const;
  // The pinned-pose rule's slide: the beams (with a return, all counted)
  // that hit at `pose` beyond those that hit at `pose` moved pin_shift_m
  // along the scan's walls (ScanWallDirection turned into the map by the
  // pose), the fewer of the two ways, with that direction in the map frame
  // in *direction_rad; nullopt when the scan shows no walls.
  std::optional<int> SlideLostBeams(const LaserScan& scan, const Pose2& pose, double* direction_rad) const;

  const RelocalizerConfig& config() const { return config_; }
  double map_diagonal_m() const { return map_diagonal_m_; }
  std::size_t keyframe_count() const;
  void ResetTracking() {
    tracker_.Reset();
    last_best_.reset();
    streak_ = 0;
    persistence_.Reset();
  }

 private:
  Relocalizer(std::shared_ptr<const HybridMap> map, std::shared_ptr<const OccupancyGrid> grid,
              const RelocalizerConfig& config, GistExtractor gist);
  RelocCandidate Candidate(const RelocObservation& observation, std::size_t cluster, const OrbFeatures& query,
                           const CameraInfo& camera, const Pose3& T_base_camera, const LaserScan& scan,
                           RelocAttempt* attempt) const;
  // The persistence rule (header) on an attempt the verdict has decided; an
  // unpinned pose (the pinned-pose rule) never counts.
  void ApplyPersistence(const RelocCandidate& best, std::optional<double> current_fit, bool pinned, RelocAttempt& a);

  std::shared_ptr<const HybridMap> map_;
  std::shared_ptr<const OccupancyGrid> grid_;
  RelocalizerConfig config_;
  GistExtractor gist_;
  std::unique_ptr<GistIndex> index_;
  KeyframeClusterTracker tracker_;
  std::optional<KeyframeCluster> last_best_;  // the previous observation's best cluster
  int streak_ = 0;                            // observations in a row whose best cluster was in its range
  RelocPersistence persistence_;              // the persistence rule's count
  double map_diagonal_m_ = 0.0;
};

}  // namespace locstudio
