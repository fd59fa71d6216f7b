#pragma once
// Keyframe retrieval by GIST: the n keyframes nearest a query descriptor by
// the Minkowski distance of "A Study of Sensor-Fusion Mechanism for Mobile
// Robot Global Localization", section 5.2, Eq. 1, with p = 2 (L2):
//
//   d_rs = (sum_n |g_r(n) - g_s(n)|^2)^(1/2)
//
// The descriptors sit in one contiguous row-major float matrix (no
// allocation per keyframe). A query reads all of it, so memory bandwidth
// bounds it (10 000 x 960 floats = 38 MB); TopN therefore runs in two passes
// where the CPU has AVX2, FMA and F16C:
//
//  1. a first pass over a half-precision copy of the matrix (half the bytes)
//     gives each row an approximate distance d~ with a proven bound:
//     |d~ - d| <= ||h_r - g_r|| + slack, h_r the row in half precision
//     (triangle inequality; ||h_r - g_r|| is measured once, in Add), slack a
//     relative 1e-4 for float rounding in both sums;
//  2. every row whose lower bound is within the n-th smallest upper bound is
//     re-ranked with its exact float distance.
//
// So TopN returns exactly what TopNExact (one float pass, partial sort)
// returns, bit for bit; the half copy costs another half of the matrix in
// memory. Results are sorted by distance ascending, equal distances in the
// order the keyframes were added.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

struct GistMatch {
  std::int64_t id = 0;    // as given to Add
  float distance = 0.0f;  // d_rs, Eq. 1 with p = 2

  bool operator==(const GistMatch&) const = default;
};

class GistIndex {
 public:
  explicit GistIndex(int dimension);

  int dimension() const { return dimension_; }
  std::size_t size() const { return ids_.size(); }
  void Reserve(std::size_t count);

  // Appends one keyframe's descriptor. A descriptor of another length, or
  // with a value that is not finite, is kInvalidArgument (nothing added).
  Status Add(std::span<const float> descriptor, std::int64_t id);

  // The min(n, size()) nearest keyframes. n < 0, or a query of another
  // length or with a value that is not finite, is kInvalidArgument.
  Expected<std::vector<GistMatch>> TopN(std::span<const float> query, int n) const;
  // The same by one exact pass and a partial sort: the reference TopN is
  // tested against.
  Expected<std::vector<GistMatch>> TopNExact(std::span<const float> query, int n) const;

  // Whether TopN takes the half-precision first pass on this CPU.
  static bool HasFastPath();

 private:
  Status CheckQuery(std::span<const float> query, int n) const;
  std::vector<GistMatch> RankRows(std::span<const float> query, std::vector<std::size_t> rows, int n) const;

  int dimension_ = 0;
  std::vector<float> rows_;               // size() x dimension_, row-major
  std::vector<std::uint16_t> half_rows_;  // the same in IEEE 754 half precision
  std::vector<float> half_error_;         // per row, ||h_r - g_r||
  std::vector<std::int64_t> ids_;
};

}  // namespace locstudio
