#pragma once
// The pose histogram of KLD-sampling (Fox, "Adapting the sample size in
// particle filters through KLD-sampling", IJRR 2003) with nav2_amcl's bin
// size (pf_kdtree: 0.5 m x 0.5 m x 10 deg), and the clustering of occupied
// bins into connected groups that nav2 uses to report the heaviest
// hypothesis instead of the mean of all particles.
//
// A flat open-addressing hash table reused from update to update, so the
// resampling loop allocates nothing once warm.

#include <cstdint>
#include <vector>

#include "engine/mcl/particle_set.h"

namespace locstudio {

// Fox 2003, Eq. (12): the number of samples that keeps the KL divergence
// between the sample-based and the true posterior below pf_err with
// probability 1 - delta, for k occupied bins:
//   n = (k - 1) / (2 pf_err) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3,
// with z = pf_z used as the normal quantile directly, as nav2 does. The bound
// is 0 for k <= 1 (nav2 returns max_particles there; a cloud within one bin
// has converged, so we keep Fox's value). Clamped to [min, max].
int KldSampleLimit(int k, double pf_err, double pf_z, int min_particles, int max_particles);

class KldHistogram {
 public:
  static constexpr double kBinXY = 0.5;                   // m
  static constexpr double kBinYaw = 10.0 * M_PI / 180.0;  // rad

  // Empties the histogram, sized for up to `max_samples` insertions.
  void Reset(std::size_t max_samples);
  // Adds a pose; returns its bin index (0 .. bins()-1).
  int Insert(const Pose2& pose);
  int bins() const { return static_cast<int>(bin_keys_.size()); }

  // Connected groups of bins (26-neighbourhood, yaw wraps around), over the
  // bins inserted since Reset(). Returns the number of clusters; label(bin)
  // gives each bin's cluster.
  int Cluster();
  int label(int bin) const { return labels_[static_cast<std::size_t>(bin)]; }

 private:
  std::uint64_t KeyOf(long ix, long iy, long iyaw) const;
  int Find(std::uint64_t key) const;  // bin index or -1

  std::vector<std::uint64_t> slot_keys_;  // 0 = empty
  std::vector<int> slot_bins_;
  std::uint64_t mask_ = 0;
  std::vector<std::uint64_t> bin_keys_;
  std::vector<int> labels_;
  std::vector<int> stack_;
};

// Weighted statistics of the heaviest connected cluster of `samples` (nav2's
// pose estimate). Uses and overwrites `histogram`.
struct ClusterEstimate {
  PoseStatistics stats;
  int clusters = 0;
  double weight_fraction = 0.0;  // weight of the heaviest cluster / total
};
ClusterEstimate HeaviestCluster(const std::vector<PoseSample>& samples, KldHistogram& histogram,
                                std::vector<int>* scratch_bins, std::vector<PoseSample>* scratch_samples);

}  // namespace locstudio
