#include "engine/vision/gist_index.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace locstudio {

namespace {

// The relative rounding slack of step 1 (gist_index.h): float sums of a few
// thousand non-negative terms are good to a few 1e-6.
constexpr float kRoundingSlack = 1e-4f;

// sum (a_i - b_i)^2 in float, sixteen partial sums (a fixed order, so every
// build of this function gives the same bits).
__attribute__((target_clones("avx2", "default"))) float SquaredDistance(const float* a, const float* b, int dimension) {
  constexpr int kLanes = 16;
  float partial[kLanes] = {};
  int i = 0;
  for (; i + kLanes <= dimension; i += kLanes) {
    for (int k = 0; k < kLanes; ++k) {
      const float d = a[i + k] - b[i + k];
      partial[k] += d * d;
    }
  }
  for (int k = 0; i < dimension; ++i, ++k) {
    const float d = a[i] - b[i];
    partial[k] += d * d;
  }
  float sum = 0.0f;
  for (float p : partial) sum += p;
  return sum;
}

std::uint16_t ToHalf(float value) { return std::bit_cast<std::uint16_t>(static_cast<_Float16>(value)); }
float FromHalf(std::uint16_t bits) { return static_cast<float>(std::bit_cast<_Float16>(bits)); }

#if defined(__x86_64__)
// Step 1: squared distances of the query to every half-precision row.
__attribute__((target("avx2,fma,f16c"))) void HalfSquaredDistances(const std::uint16_t* rows, std::size_t count,
                                                                   const float* query, int dimension, float* out) {
  for (std::size_t r = 0; r < count; ++r) {
    const std::uint16_t* row = rows + r * static_cast<std::size_t>(dimension);
    __m256 sum0 = _mm256_setzero_ps();
    __m256 sum1 = _mm256_setzero_ps();
    int i = 0;
    for (; i + 16 <= dimension; i += 16) {
      const __m256 x0 = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i)));
      const __m256 x1 = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i + 8)));
      const __m256 d0 = _mm256_sub_ps(x0, _mm256_loadu_ps(query + i));
      const __m256 d1 = _mm256_sub_ps(x1, _mm256_loadu_ps(query + i + 8));
      sum0 = _mm256_fmadd_ps(d0, d0, sum0);
      sum1 = _mm256_fmadd_ps(d1, d1, sum1);
    }
    alignas(32) float lanes[8];
    _mm256_store_ps(lanes, _mm256_add_ps(sum0, sum1));
    float sum = 0.0f;
    for (float lane : lanes) sum += lane;
    for (; i < dimension; ++i) {
      const float d = _cvtsh_ss(row[i]) - query[i];
      sum += d * d;
    }
    out[r] = sum;
  }
}
#endif

}  // namespace

GistIndex::GistIndex(int dimension) : dimension_(dimension) {
  LS_CHECK(dimension > 0) << "GistIndex dimension " << dimension;
}

bool GistIndex::HasFastPath() {
#if defined(__x86_64__)
  static const bool supported =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c");
  return supported;
#else
  return false;
#endif
}

void GistIndex::Reserve(std::size_t count) {
  rows_.reserve(count * dimension_);
  half_rows_.reserve(count * dimension_);
  half_error_.reserve(count);
  ids_.reserve(count);
}

Status GistIndex::Add(std::span<const float> descriptor, std::int64_t id) {
  if (descriptor.size() != static_cast<std::size_t>(dimension_)) {
    return InvalidArgument("GIST index of dimension " + std::to_string(dimension_) + ": descriptor of length " +
                           std::to_string(descriptor.size()) + " for keyframe " + std::to_string(id));
  }
  double error = 0.0;
  for (std::size_t i = 0; i < descriptor.size(); ++i) {
    if (!std::isfinite(descriptor[i])) {
      return InvalidArgument("GIST of keyframe " + std::to_string(id) + ": value " + std::to_string(i) +
                             " is not finite");
    }
    const double e = static_cast<double>(FromHalf(ToHalf(descriptor[i]))) - static_cast<double>(descriptor[i]);
    error += e * e;
  }
  rows_.insert(rows_.end(), descriptor.begin(), descriptor.end());
  for (float value : descriptor) half_rows_.push_back(ToHalf(value));
  // A value beyond half precision's range (65504) becomes infinite: that
  // row is always re-ranked.
  half_error_.push_back(std::isfinite(error) ? static_cast<float>(std::sqrt(error) * (1.0 + 1e-6))
                                             : std::numeric_limits<float>::infinity());
  ids_.push_back(id);
  return Status::Ok();
}

Status GistIndex::CheckQuery(std::span<const float> query, int n) const {
  if (n < 0) return InvalidArgument("GIST retrieval of the " + std::to_string(n) + " nearest keyframes");
  if (query.size() != static_cast<std::size_t>(dimension_)) {
    return InvalidArgument("GIST index of dimension " + std::to_string(dimension_) + ": query of length " +
                           std::to_string(query.size()));
  }
  for (std::size_t i = 0; i < query.size(); ++i) {
    if (!std::isfinite(query[i])) return InvalidArgument("GIST query: value " + std::to_string(i) + " is not finite");
  }
  return Status::Ok();
}

// The n rows of `rows` nearest the query by exact distance, ties by row.
std::vector<GistMatch> GistIndex::RankRows(std::span<const float> query, std::vector<std::size_t> rows, int n) const {
  std::vector<std::pair<float, std::size_t>> ranked;
  ranked.reserve(rows.size());
  for (std::size_t r : rows) {
    ranked.emplace_back(SquaredDistance(&rows_[r * dimension_], query.data(), dimension_), r);
  }
  const std::size_t keep = std::min<std::size_t>(n, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + keep, ranked.end());
  std::vector<GistMatch> matches;
  matches.reserve(keep);
  for (std::size_t i = 0; i < keep; ++i) matches.push_back({ids_[ranked[i].second], std::sqrt(ranked[i].first)});
  return matches;
}

Expected<std::vector<GistMatch>> GistIndex::TopNExact(std::span<const float> query, int n) const {
  LS_RETURN_IF_ERROR(CheckQuery(query, n));
  std::vector<std::size_t> rows(size());
  std::iota(rows.begin(), rows.end(), std::size_t{0});
  return RankRows(query, std::move(rows), n);
}

Expected<std::vector<GistMatch>> GistIndex::TopN(std::span<const float> query, int n) const {
  LS_RETURN_IF_ERROR(CheckQuery(query, n));
  if (!HasFastPath() || static_cast<std::size_t>(n) >= size()) return TopNExact(query, n);
  if (n == 0) return std::vector<GistMatch>{};
#if defined(__x86_64__)
  // 1. Approximate distances from the half-precision copy, with bounds.
  std::vector<float> approx(size());
  HalfSquaredDistances(half_rows_.data(), size(), query.data(), dimension_, approx.data());
  std::vector<float> upper(size());
  for (std::size_t r = 0; r < size(); ++r) {
    approx[r] = std::sqrt(approx[r]);
    upper[r] = approx[r] * (1.0f + kRoundingSlack) + half_error_[r];
  }
  std::nth_element(upper.begin(), upper.begin() + (n - 1), upper.end());
  const float threshold = upper[n - 1];
  // 2. Exact re-rank of every row that may be among the n nearest. A row
  // beyond half precision's range has an infinite distance and bound here
  // (inf - inf): `!(lower > threshold)` keeps it.
  std::vector<std::size_t> candidates;
  for (std::size_t r = 0; r < size(); ++r) {
    const float lower = approx[r] * (1.0f - kRoundingSlack) - half_error_[r];
    if (!(lower > threshold)) candidates.push_back(r);
  }
  return RankRows(query, std::move(candidates), n);
#else
  return TopNExact(query, n);
#endif
}

}  // namespace locstudio
