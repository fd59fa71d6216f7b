#pragma once
// Keyframe clustering of Li et al., global relocalization from a hybrid
// grid/keyframe map, Sec. 6.1 (Eq. 2, Fig. 5): the n top-ranked candidate
// keyframes of a GIST retrieval (Eq. 1) are clustered with k-means; each
// cluster's centre is replaced by its best-scoring candidate; its range is
//   range(C_i) = alpha * w_vmax * sum_k p(KF_k falls in C_i)       (Eq. 2)
// with alpha * w_vmax the motion model's largest move per observation; and
// a cluster of a new observation whose centre falls in no existing
// cluster's range becomes a new cluster (the number of clusters starts at
// k and grows as the robot localizes).
//
// Choices (the paper is silent or draws it differently):
//  - The paper's Fig. 5 clusters by keyframe index along the mapping run;
//    we cluster the candidates' map positions (x, y), which the index
//    stands for on one mapping run and which still holds for a library
//    merged from several runs.
//  - p(KF_k falls in C_i) is 1 for each candidate of the cluster (the
//    paper: "determined by the number of candidate keyframes falling on the
//    cluster"), so the range is alpha * w_vmax * the cluster's size.
//  - k-means is Lloyd's, seeded deterministically: the best candidate,
//    then each next seed the candidate farthest from the seeds so far (a
//    deterministic k-means++), at most `max_iterations` rounds; k is
//    min(k, candidates) and empty clusters are dropped.
//  - "The candidate frames whose score is the highest": the one with the
//    smallest GIST distance.
//  - Tracking (KeyframeClusterTracker): a new cluster within an existing
//    one's range (centre to centre) updates it (its centre, range and size
//    become the new ones, its `observations` count grows); one outside
//    every range is added. Clusters not confirmed for `max_age`
//    observations are dropped, so the set stays bounded.

#include <cstddef>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"

namespace locstudio {

struct KeyframeClusterConfig {
  int k = 3;                // clusters per observation (the paper's value)
  double max_move_m = 0.5;  // alpha * w_vmax of Eq. 2: the largest move between two observations
  int max_iterations = 50;  // k-means rounds at most
  int max_age = 30;         // observations a tracked cluster survives without a match

  static const FieldTable<KeyframeClusterConfig>& Fields();
  Status Validate() const;
};

// One retrieved keyframe: its index in the library, its pose, its GIST
// distance to the query (Eq. 1).
struct KeyframeCandidate {
  std::size_t keyframe = 0;
  Pose2 pose;
  double distance = 0.0;
};

struct KeyframeCluster {
  std::size_t centre = 0;                          // index into the candidates: the cluster's best-scoring one
  std::vector<std::size_t> members;                // indices into the candidates
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();  // the k-means centre
  double range_m = 0.0;                            // Eq. 2
  int observations = 1;                            // observations that confirmed it (tracker)
  int age = 0;                                     // observations since it was last confirmed (tracker)
  Pose2 centre_pose;                               // the centre candidate's pose
  double centre_distance = 0.0;                    // the centre candidate's GIST distance
};

// The clusters of one observation's candidates, best first (by the centre's
// GIST distance).
std::vector<KeyframeCluster> ClusterCandidates(const std::vector<KeyframeCandidate>& candidates,
                                               const KeyframeClusterConfig& config);

// The clusters over successive observations (Sec. 6.1's comparison with
// the existing clustering result).
class KeyframeClusterTracker {
 public:
  explicit KeyframeClusterTracker(KeyframeClusterConfig config = {});
  // Clusters `candidates` and merges the result into the tracked clusters;
  // returns how many of this observation's clusters were new.
  int Update(const std::vector<KeyframeCandidate>& candidates);
  const std::vector<KeyframeCluster>& clusters() const { return clusters_; }
  void Reset() { clusters_.clear(); }

 private:
  KeyframeClusterConfig config_;
  std::vector<KeyframeCluster> clusters_;
};

}  // namespace locstudio
