#include "engine/mcl/kld_histogram.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

constexpr long kYawBins = 36;  // 360 deg / 10 deg

std::uint64_t Mix(std::uint64_t z) {  // splitmix64 finalizer
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

long FloorDiv(double v, double bin) {
  const double q = std::floor(v / bin);
  return static_cast<long>(std::clamp(q, -1e8, 1e8));
}

long WrapYaw(long k) { return ((k % kYawBins) + kYawBins) % kYawBins; }

}  // namespace

int KldSampleLimit(int k, double pf_err, double pf_z, int min_particles, int max_particles) {
  double n = 0.0;
  if (k > 1) {
    const double km1 = static_cast<double>(k - 1);
    const double b = 2.0 / (9.0 * km1);
    const double x = 1.0 - b + std::sqrt(b) * pf_z;
    n = std::ceil(km1 / (2.0 * pf_err) * x * x * x);
  }
  if (!(n >= static_cast<double>(min_particles))) return min_particles;
  if (n > static_cast<double>(max_particles)) return max_particles;
  return static_cast<int>(n);
}

std::uint64_t KldHistogram::KeyOf(long ix, long iy, long iyaw) const {
  const auto ux = static_cast<std::uint64_t>(ix + (1L << 28)) & ((1ull << 29) - 1);
  const auto uy = static_cast<std::uint64_t>(iy + (1L << 28)) & ((1ull << 29) - 1);
  // +1 keeps every key non-zero (0 marks an empty slot).
  return ((ux << 35) | (uy << 6) | static_cast<std::uint64_t>(WrapYaw(iyaw))) + 1;
}

void KldHistogram::Reset(std::size_t max_samples) {
  std::size_t cap = 16;
  while (cap < 2 * max_samples) cap <<= 1;
  if (slot_keys_.size() != cap) {
    slot_keys_.assign(cap, 0);
    slot_bins_.assign(cap, -1);
  } else {
    std::fill(slot_keys_.begin(), slot_keys_.end(), 0);
  }
  mask_ = cap - 1;
  bin_keys_.clear();
  labels_.clear();
}

int KldHistogram::Find(std::uint64_t key) const {
  for (std::uint64_t s = Mix(key) & mask_;; s = (s + 1) & mask_) {
    if (slot_keys_[s] == 0) return -1;
    if (slot_keys_[s] == key) return slot_bins_[s];
  }
}

int KldHistogram::Insert(const Pose2& pose) {
  const std::uint64_t key =
      KeyOf(FloorDiv(pose.x(), kBinXY), FloorDiv(pose.y(), kBinXY), FloorDiv(pose.yaw(), kBinYaw));
  std::uint64_t s = Mix(key) & mask_;
  for (;; s = (s + 1) & mask_) {
    if (slot_keys_[s] == key) return slot_bins_[s];
    if (slot_keys_[s] == 0) break;
  }
  if (bin_keys_.size() * 2 >= slot_keys_.size()) {  // more inserts than sized for: grow
    std::vector<std::uint64_t> keys = bin_keys_;
    Reset(slot_keys_.size());
    for (std::uint64_t k : keys) {
      std::uint64_t t = Mix(k) & mask_;
      while (slot_keys_[t] != 0) t = (t + 1) & mask_;
      slot_keys_[t] = k;
      slot_bins_[t] = static_cast<int>(bin_keys_.size());
      bin_keys_.push_back(k);
    }
    s = Mix(key) & mask_;
    while (slot_keys_[s] != 0) s = (s + 1) & mask_;
  }
  slot_keys_[s] = key;
  slot_bins_[s] = static_cast<int>(bin_keys_.size());
  bin_keys_.push_back(key);
  return slot_bins_[s];
}

int KldHistogram::Cluster() {
  labels_.assign(bin_keys_.size(), -1);
  int clusters = 0;
  for (std::size_t start = 0; start < bin_keys_.size(); ++start) {
    if (labels_[start] >= 0) continue;
    labels_[start] = clusters;
    stack_.clear();
    stack_.push_back(static_cast<int>(start));
    while (!stack_.empty()) {
      const std::uint64_t key = bin_keys_[static_cast<std::size_t>(stack_.back())] - 1;
      stack_.pop_back();
      const long ix = static_cast<long>(key >> 35) - (1L << 28);
      const long iy = static_cast<long>((key >> 6) & ((1ull << 29) - 1)) - (1L << 28);
      const long iyaw = static_cast<long>(key & 63);
      for (long dx = -1; dx <= 1; ++dx) {
        for (long dy = -1; dy <= 1; ++dy) {
          for (long dt = -1; dt <= 1; ++dt) {
            const int nb = Find(KeyOf(ix + dx, iy + dy, iyaw + dt));
            if (nb >= 0 && labels_[static_cast<std::size_t>(nb)] < 0) {
              labels_[static_cast<std::size_t>(nb)] = clusters;
              stack_.push_back(nb);
            }
          }
        }
      }
    }
    ++clusters;
  }
  return clusters;
}

ClusterEstimate HeaviestCluster(const std::vector<PoseSample>& samples, KldHistogram& histogram,
                                std::vector<int>* scratch_bins, std::vector<PoseSample>* scratch_samples) {
  ClusterEstimate out;
  histogram.Reset(samples.size());
  scratch_bins->clear();
  for (const auto& s : samples) scratch_bins->push_back(histogram.Insert(s.pose));
  out.clusters = histogram.Cluster();
  if (out.clusters <= 1) {
    out.stats = ComputeStatistics(samples);
    out.weight_fraction = 1.0;
    return out;
  }
  // Cluster weights, reusing scratch_samples' weights as the accumulator.
  std::vector<PoseSample>& acc = *scratch_samples;
  acc.assign(static_cast<std::size_t>(out.clusters), PoseSample{});
  double total = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    acc[static_cast<std::size_t>(histogram.label((*scratch_bins)[i]))].weight += samples[i].weight;
    total += samples[i].weight;
  }
  int best = 0;
  for (int c = 1; c < out.clusters; ++c) {
    if (acc[static_cast<std::size_t>(c)].weight > acc[static_cast<std::size_t>(best)].weight) best = c;
  }
  out.weight_fraction = total > 0.0 ? acc[static_cast<std::size_t>(best)].weight / total : 0.0;
  acc.clear();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (histogram.label((*scratch_bins)[i]) == best) acc.push_back(samples[i]);
  }
  out.stats = ComputeStatistics(acc);
  return out;
}

}  // namespace locstudio
