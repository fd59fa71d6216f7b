#include "engine/core/time.h"

#include <gtest/gtest.h>

namespace locstudio {
namespace {

TEST(TimeTest, ParsesSixteenDigitStampsExactly) {
  EXPECT_EQ(ParseSeconds("1305031098.6659"), 1305031098665900000);
  EXPECT_EQ(ParseSeconds("1305031102.160407"), 1305031102160407000);
  EXPECT_EQ(ParseSeconds("0.000246"), 246000);
  EXPECT_EQ(ParseSeconds("-0.913"), -913000000);
  EXPECT_EQ(ParseSeconds("12"), 12 * kNanosPerSecond);
  EXPECT_EQ(ParseSeconds("1.0000000005"), 1000000001);  // rounds the 10th digit
  EXPECT_EQ(ParseSeconds("1.5e3"), 1500 * kNanosPerSecond);
}

TEST(TimeTest, RejectsNonNumbersAndOverflow) {
  EXPECT_FALSE(ParseSeconds(""));
  EXPECT_FALSE(ParseSeconds("abc"));
  EXPECT_FALSE(ParseSeconds("1.2.3"));
  EXPECT_FALSE(ParseSeconds("."));
  EXPECT_FALSE(ParseSeconds("99999999999999999999"));
  EXPECT_FALSE(ParseSeconds("1e400"));
  EXPECT_FALSE(ParseSeconds("nan"));
}

TEST(TimeTest, FormatsExactlyAndRoundTrips) {
  EXPECT_EQ(FormatSeconds(1305031098665900000, 4), "1305031098.6659");
  EXPECT_EQ(FormatSeconds(1305031098665900000, 6), "1305031098.665900");
  EXPECT_EQ(FormatSeconds(-913000000, 3), "-0.913");
  EXPECT_EQ(FormatSeconds(1999999999, 0), "2");
  EXPECT_EQ(ParseSeconds(FormatSeconds(123456789123456789, 9)), 123456789123456789);
}

TEST(TimeTest, SecondsConversion) {
  EXPECT_EQ(SecondsToStamp(1.5), 1500000000);
  EXPECT_DOUBLE_EQ(StampToSeconds(1500000000), 1.5);
}

}  // namespace
}  // namespace locstudio
