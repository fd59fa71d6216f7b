#include "engine/core/status.h"

#include <gtest/gtest.h>

#include "engine/core/file_util.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

Expected<int> Half(int v) {
  if (v % 2 != 0) return InvalidArgument("odd: " + std::to_string(v));
  return v / 2;
}

Expected<int> Quarter(int v) {
  LS_ASSIGN_OR_RETURN(int h, Half(v));
  return Half(h);
}

TEST(StatusTest, ExpectedCarriesValueOrError) {
  EXPECT_EQ(*Quarter(8), 2);
  const auto bad = Quarter(6);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "odd: 3");
  EXPECT_EQ(ParseError("a.log", 12, "expected a number").ToString(), "parse error: a.log:12: expected a number");
}

TEST(StatusTest, CheckAbortsWithMessage) {
  EXPECT_DEATH(LS_CHECK(1 + 1 == 3) << "arithmetic", "CHECK failed: 1 \\+ 1 == 3 arithmetic");
}

TEST(FileUtilTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  testing::TempDir dir;
  const std::string path = dir.File("out.txt");
  ASSERT_TRUE(WriteFileAtomic(path, "first").ok());
  ASSERT_TRUE(WriteFileAtomic(path, "second").ok());
  EXPECT_EQ(*ReadFileToString(path), "second");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_EQ(ReadFileToString(dir.File("missing")).status().code(), StatusCode::kNotFound);
  EXPECT_FALSE(WriteFileAtomic("/proc/forbidden/x", "y").ok());
}

}  // namespace
}  // namespace locstudio
