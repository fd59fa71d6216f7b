// GistIndex (engine/vision/gist_index.h): Eq. 1 with p = 2, order and ties,
// sizes, errors, and the two-pass TopN equal to the exact scan.
#include "engine/vision/gist_index.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/rng.h"

namespace locstudio {
namespace {

std::vector<GistMatch> Top(const GistIndex& index, const std::vector<float>& query, int n) {
  Expected<std::vector<GistMatch>> matches = index.TopN(query, n);
  EXPECT_TRUE(matches.ok()) << matches.status().ToString();
  return matches.ok() ? matches.value() : std::vector<GistMatch>{};
}

TEST(GistIndexTest, DistancesAreL2AndSortedAscending) {
  GistIndex index(3);
  ASSERT_TRUE(index.Add(std::vector<float>{3, 4, 0}, 30).ok());   // 5 from the origin
  ASSERT_TRUE(index.Add(std::vector<float>{1, 0, 0}, 10).ok());   // 1
  ASSERT_TRUE(index.Add(std::vector<float>{0, 0, 12}, 40).ok());  // 12
  ASSERT_TRUE(index.Add(std::vector<float>{2, 2, 1}, 20).ok());   // 3
  const std::vector<GistMatch> matches = Top(index, {0, 0, 0}, 4);
  const std::vector<GistMatch> expected = {{10, 1.0f}, {20, 3.0f}, {30, 5.0f}, {40, 12.0f}};
  EXPECT_EQ(matches, expected);
  const std::vector<GistMatch> two = Top(index, {0, 0, 0}, 2);
  EXPECT_EQ(two, (std::vector<GistMatch>{{10, 1.0f}, {20, 3.0f}}));
}

TEST(GistIndexTest, EqualDistancesKeepTheOrderKeyframesWereAdded) {
  GistIndex index(2);
  for (std::int64_t id : {5, 3, 9, 1}) ASSERT_TRUE(index.Add(std::vector<float>{1, 1}, id).ok());
  ASSERT_TRUE(index.Add(std::vector<float>{0, 0}, 7).ok());
  const std::vector<GistMatch> matches = Top(index, {0, 0}, 3);
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].id, 7);
  EXPECT_EQ(matches[1].id, 5);
  EXPECT_EQ(matches[2].id, 3);
}

TEST(GistIndexTest, MoreThanSizeReturnsEveryKeyframe) {
  GistIndex index(2);
  EXPECT_TRUE(Top(index, {0, 0}, 5).empty());
  ASSERT_TRUE(index.Add(std::vector<float>{1, 0}, 1).ok());
  ASSERT_TRUE(index.Add(std::vector<float>{2, 0}, 2).ok());
  EXPECT_EQ(Top(index, {0, 0}, 10).size(), 2u);
  EXPECT_TRUE(Top(index, {0, 0}, 0).empty());
}

TEST(GistIndexTest, BadDescriptorsAndQueriesAreErrors) {
  GistIndex index(3);
  EXPECT_EQ(index.Add(std::vector<float>{1, 2}, 1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.Add(std::vector<float>{1, NAN, 2}, 1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.Add(std::vector<float>{1, INFINITY, 2}, 1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.Add(std::vector<float>{1, -2e15f, 2}, 1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.size(), 0u);
  ASSERT_TRUE(index.Add(std::vector<float>{1, 2, 3}, 1).ok());
  EXPECT_EQ(index.TopN(std::vector<float>{1, 2}, 1).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.TopN(std::vector<float>{1, 2, NAN}, 1).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.TopN(std::vector<float>{1, 2, 3}, -1).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index.TopNExact(std::vector<float>{1, 2}, 1).status().code(), StatusCode::kInvalidArgument);
}

// Random 960-value descriptors, with near-duplicates (distances that differ
// far below the 7-bit pass's resolution), exact duplicates, one row with a
// value far outside the others' range and negative queries: the two-pass
// TopN gives what the exact scan gives, bit for bit.
TEST(GistIndexTest, TopNEqualsTheExactScan) {
  if (!GistIndex::HasFastPath()) GTEST_LOG_(INFO) << "no AVX2 here: TopN is the exact scan";
  Rng rng(5);
  const int dimension = 960;
  GistIndex index(dimension);
  std::vector<std::vector<float>> rows;
  for (int k = 0; k < 3000; ++k) {
    std::vector<float> row(dimension);
    if (k % 10 == 9) {
      row = rows[rng.UniformInt(0, k - 1)];
      row[rng.UniformInt(0, dimension - 1)] += static_cast<float>(rng.Uniform(-1e-4, 1e-4));
    } else if (k % 97 == 0 && k > 0) {
      row = rows[k - 1];
    } else {
      for (float& value : row) value = static_cast<float>(rng.Uniform(0.0, 0.3));
    }
    if (k == 1234) row[17] = 1e6f;
    if (k == 2000) row[3] = -50.0f;
    ASSERT_TRUE(index.Add(row, 1000 + k).ok());
    rows.push_back(row);
  }
  for (int q = 0; q < 40; ++q) {
    std::vector<float> query = rows[rng.UniformInt(0, rows.size() - 1)];
    for (float& value : query) value += static_cast<float>(rng.Gaussian(0.0, q % 2 == 0 ? 0.001 : 0.05));
    if (q % 5 == 0) query[q] = -1.0f;
    for (int n : {1, 10, 50}) {
      const std::vector<GistMatch> fast = Top(index, query, n);
      const Expected<std::vector<GistMatch>> exact = index.TopNExact(query, n);
      ASSERT_TRUE(exact.ok());
      ASSERT_EQ(fast.size(), static_cast<std::size_t>(n));
      EXPECT_EQ(fast, exact.value()) << "query " << q << " n " << n;
      for (std::size_t i = 1; i < fast.size(); ++i) EXPECT_LE(fast[i - 1].distance, fast[i].distance);
    }
  }
  // The rows with a value outside the others' range are found.
  const std::vector<GistMatch> huge = Top(index, rows[1234], 1);
  ASSERT_EQ(huge.size(), 1u);
  EXPECT_EQ(huge[0], (GistMatch{2234, 0.0f}));
  const std::vector<GistMatch> negative = Top(index, rows[2000], 2);
  ASSERT_EQ(negative.size(), 2u);
  EXPECT_EQ(negative[0], (GistMatch{3000, 0.0f}));
}

}  // namespace
}  // namespace locstudio
