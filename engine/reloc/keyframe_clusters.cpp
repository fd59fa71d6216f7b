#include "engine/reloc/keyframe_clusters.h"

#include <algorithm>
#include <limits>
#include <string>

namespace locstudio {

const FieldTable<KeyframeClusterConfig>& KeyframeClusterConfig::Fields() {
  using C = KeyframeClusterConfig;
  static const auto table =
      FieldTable<C>()
          .Int("k", &C::k, "clusters", 1, 100, "k-means clusters per observation (Sec. 6.1: 3)")
          .Double("max_move", &C::max_move_m, "m", 0.0, 100.0,
                  "alpha * w_vmax of Eq. 2: the largest move between two observations; a cluster's range is this "
                  "times its candidates")
          .Int("max_iterations", &C::max_iterations, "", 1, 1000, "k-means rounds at most")
          .Int("max_age", &C::max_age, "observations", 1, 100000,
               "a tracked cluster no observation confirmed for this long is dropped");
  return table;
}

Status KeyframeClusterConfig::Validate() const {
  if (k < 1) return InvalidArgument("k: must be >= 1, got " + std::to_string(k));
  if (!(max_move_m >= 0.0)) return InvalidArgument("max_move: must be >= 0 m");
  if (max_iterations < 1) return InvalidArgument("max_iterations: must be >= 1");
  if (max_age < 1) return InvalidArgument("max_age: must be >= 1");
  return Status::Ok();
}

namespace {

Eigen::Vector2d At(const KeyframeCandidate& c) { return c.pose.translation(); }

// Deterministic seeds: the best candidate, then the farthest from the seeds.
std::vector<Eigen::Vector2d> Seeds(const std::vector<KeyframeCandidate>& c, std::size_t k) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (c[i].distance < c[best].distance) best = i;
  }
  std::vector<Eigen::Vector2d> seeds{At(c[best])};
  while (seeds.size() < k) {
    double far = -1.0;
    std::size_t pick = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& s : seeds) nearest = std::min(nearest, (At(c[i]) - s).squaredNorm());
      if (nearest > far) far = nearest, pick = i;
    }
    if (far <= 0.0) break;  // fewer distinct positions than k
    seeds.push_back(At(c[pick]));
  }
  return seeds;
}

// Lloyd's iterations; the assignment of each candidate to a centre.
std::vector<std::size_t> KMeans(const std::vector<KeyframeCandidate>& c, std::vector<Eigen::Vector2d>* centres,
                                int max_iterations) {
  std::vector<std::size_t> label(c.size(), 0);
  for (int it = 0; it < max_iterations; ++it) {
    bool changed = it == 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      std::size_t best = 0;
      for (std::size_t j = 1; j < centres->size(); ++j) {
        if ((At(c[i]) - (*centres)[j]).squaredNorm() < (At(c[i]) - (*centres)[best]).squaredNorm()) best = j;
      }
      changed |= best != label[i];
      label[i] = best;
    }
    if (!changed) break;
    std::vector<Eigen::Vector2d> sum(centres->size(), Eigen::Vector2d::Zero());
    std::vector<int> count(centres->size(), 0);
    for (std::size_t i = 0; i < c.size(); ++i) sum[label[i]] += At(c[i]), ++count[label[i]];
    for (std::size_t j = 0; j < centres->size(); ++j) {
      if (count[j] > 0) (*centres)[j] = sum[j] / count[j];
    }
  }
  return label;
}

}  // namespace

std::vector<KeyframeCluster> ClusterCandidates(const std::vector<KeyframeCandidate>& candidates,
                                               const KeyframeClusterConfig& config) {
  std::vector<KeyframeCluster> out;
  if (candidates.empty()) return out;
  const std::size_t k = std::min(candidates.size(), static_cast<std::size_t>(std::max(1, config.k)));
  std::vector<Eigen::Vector2d> centres = Seeds(candidates, k);
  const std::vector<std::size_t> label = KMeans(candidates, &centres, config.max_iterations);
  for (std::size_t j = 0; j < centres.size(); ++j) {
    KeyframeCluster cl;
    cl.mean = centres[j];
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (label[i] != j) continue;
      if (cl.members.empty() || candidates[i].distance < candidates[cl.centre].distance) cl.centre = i;
      cl.members.push_back(i);
    }
    if (cl.members.empty()) continue;
    cl.range_m = config.max_move_m * static_cast<double>(cl.members.size());  // Eq. 2, p = 1 per member
    cl.centre_pose = candidates[cl.centre].pose;
    cl.centre_distance = candidates[cl.centre].distance;
    out.push_back(std::move(cl));
  }
  std::stable_sort(out.begin(), out.end(), [](const KeyframeCluster& a, const KeyframeCluster& b) {
    return a.centre_distance < b.centre_distance;
  });
  return out;
}

KeyframeClusterTracker::KeyframeClusterTracker(KeyframeClusterConfig config) : config_(config) {}

int KeyframeClusterTracker::Update(const std::vector<KeyframeCandidate>& candidates) {
  for (KeyframeCluster& t : clusters_) ++t.age;
  const std::size_t tracked = clusters_.size();
  std::vector<bool> confirmed(tracked, false);
  int added = 0;
  // Best first: a tracked cluster two new ones fall in keeps the better.
  for (KeyframeCluster& fresh : ClusterCandidates(candidates, config_)) {
    std::size_t match = tracked;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < tracked; ++t) {
      const double d = (fresh.centre_pose.translation() - clusters_[t].centre_pose.translation()).norm();
      if (d <= clusters_[t].range_m && d < nearest) match = t, nearest = d;
    }
    if (match == tracked) {
      clusters_.push_back(std::move(fresh));
      ++added;
    } else if (!confirmed[match]) {
      confirmed[match] = true;
      fresh.observations = clusters_[match].observations + 1;
      clusters_[match] = std::move(fresh);
    }
  }
  clusters_.erase(std::remove_if(clusters_.begin(), clusters_.end(),
                                 [&](const KeyframeCluster& t) { return t.age > config_.max_age; }),
                  clusters_.end());
  return added;
}

}  // namespace locstudio
