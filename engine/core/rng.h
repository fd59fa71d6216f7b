#pragma once
// Seeded random numbers. No global generator: whoever runs a stochastic
// algorithm owns an Rng and passes it down, so a run is repeatable bit for
// bit from its seed.

#include <cstdint>
#include <random>

namespace locstudio {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed), seed_(seed) {}

  std::uint64_t seed() const { return seed_; }
  // Uniform in [lo, hi).
  double Uniform(double lo = 0.0, double hi = 1.0);
  // Uniform integer in [lo, hi].
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  double Gaussian(double mean, double stddev);
  // A fresh seed for a sub-component, so adding draws in one component does
  // not shift the sequence of another.
  std::uint64_t Fork();

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  std::uint64_t seed_;
};

}  // namespace locstudio
