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
// where the CPU has AVX2:
//
//  1. a first pass over a 7-bit copy of the matrix (a quarter of the bytes):
//     each row r is kept as codes c in 0..127, g^_r = min_r + step_r c, and
//     the query as q^ = qstep s, s in -127..127, so that sum c s is exact in
//     integers (vpmaddubsw) and d~ = ||g^_r - q^|| follows from it and the
//     row's stored sums. By the triangle inequality,
//       |d~ - d| <= ||g^_r - g_r|| + ||q^ - q|| (+ double rounding),
//     where ||g^_r - g_r|| is measured once, in Add, and ||q^ - q|| once
//     per query; a relative 1e-4 covers float rounding in the exact sum;
//  2. every row whose lower bound is within the n-th smallest upper bound is
//     re-ranked with its exact float distance.
//
// So TopN returns exactly what TopNExact (one float pass, partial sort)
// returns, bit for bit; the 7-bit copy costs another quarter of the matrix
// in memory. Results are sorted by distance ascending, equal distances in
// the order the keyframes were added.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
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
  // with a value that is not finite or of magnitude 1e15 or more (beyond
  // what a float distance holds), is kInvalidArgument (nothing added).
  Status Add(std::span<const float> descriptor, std::int64_t id);

  // The min(n, size()) nearest keyframes. n < 0, or a query of another
  // length or with a value Add would refuse, is kInvalidArgument.
  Expected<std::vector<GistMatch>> TopN(std::span<const float> query, int n) const;
  // The same by one exact pass and a partial sort: the reference TopN is
  // tested against.
  Expected<std::vector<GistMatch>> TopNExact(std::span<const float> query, int n) const;
  // The largest distance from `query` to any keyframe (0 for an empty
  // index), one exact float pass: what a min-max normalization of the
  // query's distances needs (engine/reloc/pose_judgement.h).
  Expected<float> Farthest(std::span<const float> query) const;

  // Whether TopN takes the 7-bit first pass on this CPU.
  static bool HasFastPath();

 private:
  // Step 1's view of one row: g^ = min + step c.
  struct RowCode {
    double min = 0.0;
    double step = 0.0;
    double error = 0.0;          // ||g^ - g||, rounded up
    double sum_squares = 0.0;    // sum g^_i^2
    std::int64_t sum_codes = 0;  // sum c_i
  };

  Status CheckValues(std::span<const float> values, const std::string& what) const;
  Status CheckQuery(std::span<const float> query, int n) const;
  std::vector<GistMatch> RankRows(std::span<const float> query, std::vector<std::size_t> rows, int n) const;

  int dimension_ = 0;
  int code_stride_ = 0;              // dimension_ rounded up to 32, the tail zero
  std::vector<float> rows_;          // size() x dimension_, row-major
  std::vector<std::uint8_t> codes_;  // size() x code_stride_, 0..127
  std::vector<RowCode> row_codes_;
  std::vector<std::int64_t> ids_;
};

}  // namespace locstudio
