// Keyframe clustering, Sec. 6.1 and Eq. 2 of the relocalization paper, on
// hand-placed candidates: three groups give three clusters centred on each
// group's best candidate with the range alpha * w_vmax * size; over
// successive observations a cluster within an existing one's range
// confirms it and one outside every range is new; stale clusters go.

#include <gtest/gtest.h>

#include <vector>

#include "engine/reloc/keyframe_clusters.h"

namespace locstudio {
namespace {

KeyframeCandidate At(std::size_t keyframe, double x, double y, double distance) {
  return {keyframe, Pose2(x, y, 0.0), distance};
}

// Group A near (0, 0), B near (10, 0), C near (0, 10), shifted by `dx`.
std::vector<KeyframeCandidate> ThreeGroups(double dx = 0.0) {
  return {At(0, 0.0 + dx, 0.0, 1.0),  At(1, 0.2 + dx, 0.0, 1.5),  At(2, 0.0 + dx, 0.2, 2.0),
          At(3, 10.0 + dx, 0.0, 0.5), At(4, 10.2 + dx, 0.0, 3.0), At(5, 0.0 + dx, 10.0, 2.5),
          At(6, 0.0 + dx, 10.2, 2.6), At(7, 0.2 + dx, 10.0, 0.8), At(8, 0.1 + dx, 10.1, 4.0)};
}

TEST(KeyframeClustersTest, ThreeGroupsGiveThreeClustersWithEquationTwoRanges) {
  KeyframeClusterConfig c;  // k = 3
  c.max_move_m = 0.5;
  const auto candidates = ThreeGroups();
  const std::vector<KeyframeCluster> clusters = ClusterCandidates(candidates, c);
  ASSERT_EQ(clusters.size(), 3u);
  // Best first by the centre's GIST distance: B (0.5), C (0.8), A (1.0).
  EXPECT_EQ(candidates[clusters[0].centre].keyframe, 3u);
  EXPECT_EQ(candidates[clusters[1].centre].keyframe, 7u);
  EXPECT_EQ(candidates[clusters[2].centre].keyframe, 0u);
  EXPECT_EQ(clusters[0].members.size(), 2u);
  EXPECT_EQ(clusters[1].members.size(), 4u);
  EXPECT_EQ(clusters[2].members.size(), 3u);
  // Eq. 2 with p = 1 per member: 0.5 m x 2, 4, 3.
  EXPECT_DOUBLE_EQ(clusters[0].range_m, 1.0);
  EXPECT_DOUBLE_EQ(clusters[1].range_m, 2.0);
  EXPECT_DOUBLE_EQ(clusters[2].range_m, 1.5);
  // The centre is the best candidate, the k-means mean the group's mean.
  EXPECT_NEAR(clusters[1].centre_pose.translation().x(), 0.2, 1e-12);
  EXPECT_NEAR(clusters[1].mean.x(), 0.075, 1e-12);
  EXPECT_NEAR(clusters[1].mean.y(), 10.075, 1e-12);
  EXPECT_NEAR(clusters[2].mean.x(), 0.2 / 3.0, 1e-12);
}

TEST(KeyframeClustersTest, FewerCandidatesOrPlacesThanK) {
  const KeyframeClusterConfig c;
  EXPECT_TRUE(ClusterCandidates({}, c).empty());
  EXPECT_EQ(ClusterCandidates({At(0, 1, 1, 1.0), At(1, 5, 5, 2.0)}, c).size(), 2u);
  // Three keyframes at one place are one cluster, whatever k.
  const auto same = ClusterCandidates({At(0, 1, 1, 3.0), At(1, 1, 1, 1.0), At(2, 1, 1, 2.0)}, c);
  ASSERT_EQ(same.size(), 1u);
  EXPECT_EQ(same[0].members.size(), 3u);
  EXPECT_EQ(same[0].centre, 1u);
}

TEST(KeyframeClustersTest, TrackerConfirmsClustersInRangeAndAddsOthers) {
  KeyframeClusterConfig c;
  c.max_move_m = 0.5;
  KeyframeClusterTracker tracker(c);
  EXPECT_EQ(tracker.Update(ThreeGroups()), 3);
  // 0.3 m on: each new centre within its cluster's range (1.0 m or more).
  EXPECT_EQ(tracker.Update(ThreeGroups(0.3)), 0);
  ASSERT_EQ(tracker.clusters().size(), 3u);
  for (const KeyframeCluster& t : tracker.clusters()) {
    EXPECT_EQ(t.observations, 2);
    EXPECT_EQ(t.age, 0);
  }
  // A fourth place, far from every range: a new cluster.
  EXPECT_EQ(tracker.Update({At(9, 30.0, 30.0, 0.1)}), 1);
  EXPECT_EQ(tracker.clusters().size(), 4u);
  // One cluster an observation (k = 1): 1.5 m on is beyond B's range of
  // 1.0 m, so a new cluster, and the old one ages.
  c.k = 1;
  KeyframeClusterTracker moved(c);
  EXPECT_EQ(moved.Update({At(3, 10.0, 0.0, 0.5), At(4, 10.2, 0.0, 3.0)}), 1);
  EXPECT_EQ(moved.Update({At(3, 11.5, 0.0, 0.5), At(4, 11.7, 0.0, 3.0)}), 1);
  ASSERT_EQ(moved.clusters().size(), 2u);
  EXPECT_EQ(moved.clusters()[0].age, 1);
  // 0.8 m on is within it: confirmed.
  EXPECT_EQ(moved.Update({At(3, 12.3, 0.0, 0.5), At(4, 12.5, 0.0, 3.0)}), 0);
  EXPECT_EQ(moved.clusters()[1].observations, 2);
}

TEST(KeyframeClustersTest, ClustersNoObservationConfirmsAreDropped) {
  KeyframeClusterConfig c;
  c.max_age = 2;
  KeyframeClusterTracker tracker(c);
  tracker.Update({At(0, 0, 0, 1.0)});
  for (int i = 0; i < 2; ++i) tracker.Update({At(1, 50, 50, 1.0)});
  EXPECT_EQ(tracker.clusters().size(), 2u);  // (0, 0) is 2 observations old
  tracker.Update({At(1, 50, 50, 1.0)});
  ASSERT_EQ(tracker.clusters().size(), 1u);  // now 3 > max_age
  EXPECT_NEAR(tracker.clusters()[0].centre_pose.translation().x(), 50.0, 1e-12);
}

TEST(KeyframeClustersTest, BadConfigsAreRefused) {
  KeyframeClusterConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.k = 0;
  EXPECT_FALSE(c.Validate().ok());
  c = {};
  c.max_move_m = -1.0;
  EXPECT_FALSE(c.Validate().ok());
}

}  // namespace
}  // namespace locstudio
