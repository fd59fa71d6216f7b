#include "engine/vision/gist_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace locstudio {

namespace {

constexpr int kCodeMax = 127;         // 7 bits: vpmaddubsw's pair sums stay within int16
constexpr int kCodeBlock = 32;        // codes per AVX2 register
constexpr double kValueLimit = 1e15;  // |value| below this: every float distance is finite
// The relative rounding slack of step 1 (gist_index.h): float sums of a few
// thousand non-negative terms are good to a few 1e-6.
constexpr double kRoundingSlack = 1e-4;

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

#if defined(__x86_64__)
// Step 1: sum_i c_i s_i for every row, exact. `stride` is a multiple of 32.
__attribute__((target("avx2"))) void CodeDots(const std::uint8_t* codes, std::size_t count, int stride,
                                              const std::int8_t* query, std::int64_t* out) {
  const __m256i ones = _mm256_set1_epi16(1);
  for (std::size_t r = 0; r < count; ++r) {
    const std::uint8_t* row = codes + r * static_cast<std::size_t>(stride);
    __m256i sum = _mm256_setzero_si256();
    for (int i = 0; i < stride; i += kCodeBlock) {
      const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + i));
      const __m256i s = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(query + i));
      // Pairs of 7-bit x 8-bit products fit int16 (2 * 127 * 127); int32
      // lanes then hold up to 2^31 / (4 * 127 * 127) = 33 000 blocks.
      sum = _mm256_add_epi32(sum, _mm256_madd_epi16(_mm256_maddubs_epi16(c, s), ones));
    }
    __m128i x = _mm_add_epi32(_mm256_castsi256_si128(sum), _mm256_extracti128_si256(sum, 1));
    x = _mm_add_epi32(x, _mm_shuffle_epi32(x, 0x4e));
    x = _mm_add_epi32(x, _mm_shuffle_epi32(x, 0xb1));
    out[r] = _mm_cvtsi128_si32(x);
  }
}
#endif

}  // namespace

GistIndex::GistIndex(int dimension)
    : dimension_(dimension), code_stride_((dimension + kCodeBlock - 1) / kCodeBlock * kCodeBlock) {
  LS_CHECK(dimension > 0 && dimension <= 1'000'000) << "GistIndex dimension " << dimension;
}

bool GistIndex::HasFastPath() {
#if defined(__x86_64__)
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

void GistIndex::Reserve(std::size_t count) {
  rows_.reserve(count * dimension_);
  codes_.reserve(count * code_stride_);
  row_codes_.reserve(count);
  ids_.reserve(count);
}

Status GistIndex::CheckValues(std::span<const float> values, const std::string& what) const {
  if (values.size() != static_cast<std::size_t>(dimension_)) {
    return InvalidArgument("GIST index of dimension " + std::to_string(dimension_) + ": " + what + " of length " +
                           std::to_string(values.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(std::abs(static_cast<double>(values[i])) < kValueLimit)) {
      return InvalidArgument(what + ": value " + std::to_string(i) + " (" + std::to_string(values[i]) +
                             ") is not a finite number below 1e15 in magnitude");
    }
  }
  return Status::Ok();
}

Status GistIndex::Add(std::span<const float> descriptor, std::int64_t id) {
  LS_RETURN_IF_ERROR(CheckValues(descriptor, "descriptor of keyframe " + std::to_string(id)));
  const auto [lo, hi] = std::minmax_element(descriptor.begin(), descriptor.end());
  RowCode code;
  code.min = *lo;
  code.step = (static_cast<double>(*hi) - code.min) / kCodeMax;
  double error = 0.0;
  const std::size_t start = codes_.size();
  codes_.resize(start + code_stride_, 0);
  for (int i = 0; i < dimension_; ++i) {
    const double value = descriptor[i];
    const int c = code.step > 0.0 ? static_cast<int>(std::lround((value - code.min) / code.step)) : 0;
    codes_[start + i] = static_cast<std::uint8_t>(std::clamp(c, 0, kCodeMax));
    const double approx = code.min + code.step * codes_[start + i];
    error += (approx - value) * (approx - value);
    code.sum_squares += approx * approx;
    code.sum_codes += codes_[start + i];
  }
  code.error = std::sqrt(error) * (1.0 + 1e-9) + 1e-300;
  rows_.insert(rows_.end(), descriptor.begin(), descriptor.end());
  row_codes_.push_back(code);
  ids_.push_back(id);
  return Status::Ok();
}

Status GistIndex::CheckQuery(std::span<const float> query, int n) const {
  if (n < 0) return InvalidArgument("GIST retrieval of the " + std::to_string(n) + " nearest keyframes");
  return CheckValues(query, "GIST query");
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

Expected<float> GistIndex::Farthest(std::span<const float> query) const {
  LS_RETURN_IF_ERROR(CheckQuery(query, 0));
  float worst = 0.0f;
  for (std::size_t r = 0; r < size(); ++r) {
    worst = std::max(worst, SquaredDistance(&rows_[r * dimension_], query.data(), dimension_));
  }
  return std::sqrt(worst);
}

Expected<std::vector<GistMatch>> GistIndex::TopN(std::span<const float> query, int n) const {
  LS_RETURN_IF_ERROR(CheckQuery(query, n));
  if (!HasFastPath() || static_cast<std::size_t>(n) >= size()) return TopNExact(query, n);
  if (n == 0) return std::vector<GistMatch>{};
#if defined(__x86_64__)
  // 1. The query in 8 bits, q^ = qstep s, and its own error ||q^ - q||.
  double largest = 0.0;
  for (float value : query) largest = std::max(largest, std::abs(static_cast<double>(value)));
  const double qstep = largest / kCodeMax;
  std::vector<std::int8_t> s(code_stride_, 0);
  double query_error = 0.0, query_squares = 0.0;
  std::int64_t query_sum = 0;
  for (int i = 0; i < dimension_; ++i) {
    const double value = query[i];
    s[i] =
        static_cast<std::int8_t>(qstep > 0.0 ? std::clamp<long>(std::lround(value / qstep), -kCodeMax, kCodeMax) : 0);
    const double approx = qstep * s[i];
    query_error += (approx - value) * (approx - value);
    query_squares += approx * approx;
    query_sum += s[i];
  }
  query_error = std::sqrt(query_error) * (1.0 + 1e-9);
  //    d~ from sum c s and the stored sums, with its bounds.
  std::vector<std::int64_t> dots(size());
  CodeDots(codes_.data(), size(), code_stride_, s.data(), dots.data());
  std::vector<double> lower(size()), upper(size());
  for (std::size_t r = 0; r < size(); ++r) {
    const RowCode& code = row_codes_[r];
    // sum g^_i q^_i = qstep (min sum s + step sum c s)
    const double cross = qstep * (code.min * static_cast<double>(query_sum) + code.step * static_cast<double>(dots[r]));
    const double squared = code.sum_squares - 2.0 * cross + query_squares;
    // Rounding of that sum in double, with a wide margin: |sqrt(a) - sqrt(b)| <= sqrt(|a - b|).
    const double rounding = std::sqrt(64.0 * std::numeric_limits<double>::epsilon() *
                                      (code.sum_squares + 2.0 * std::abs(cross) + query_squares));
    const double approx = std::sqrt(std::max(squared, 0.0));
    const double bound = code.error + query_error + rounding;
    lower[r] = (approx - bound) * (1.0 - kRoundingSlack);
    upper[r] = (approx + bound) * (1.0 + kRoundingSlack);
  }
  std::vector<double> uppers = upper;
  std::nth_element(uppers.begin(), uppers.begin() + (n - 1), uppers.end());
  const double threshold = uppers[n - 1];
  // 2. Exact re-rank of every row that may be among the n nearest.
  std::vector<std::size_t> candidates;
  for (std::size_t r = 0; r < size(); ++r) {
    if (lower[r] <= threshold) candidates.push_back(r);
  }
  return RankRows(query, std::move(candidates), n);
#else
  return TopNExact(query, n);
#endif
}

}  // namespace locstudio
