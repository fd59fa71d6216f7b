#include "engine/io/text_reader.h"

#include "engine/core/file_util.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

TEST(TextReaderTest, ReadsPlainAndGzipLinesWithNumbers) {
  testing::TempDir dir;
  testing::WriteText(dir.File("a.txt"), "one\r\ntwo\n\nlast");
  gzFile gz = gzopen(dir.File("b.gz").c_str(), "wb");
  gzputs(gz, "one\ntwo\n");
  gzclose(gz);
  for (const char* name : {"a.txt", "b.gz"}) {
    auto r = TextReader::Open(dir.File(name));
    ASSERT_TRUE(r.ok());
    std::string line;
    ASSERT_TRUE((*r)->NextLine(&line));
    EXPECT_EQ(line, "one");
    ASSERT_TRUE((*r)->NextLine(&line));
    EXPECT_EQ(line, "two");
    EXPECT_EQ((*r)->line_number(), 2);
    EXPECT_EQ((*r)->Error("x").message(), dir.File(name) + ":2: x");
  }
}

TEST(TextReaderTest, TruncatedGzipIsAnErrorNotAnEndOfFile) {
  testing::TempDir dir;
  gzFile gz = gzopen(dir.File("c.gz").c_str(), "wb");
  for (int i = 0; i < 5000; ++i) gzprintf(gz, "line %d with some text to compress\n", i);
  gzclose(gz);
  const std::string bytes = *ReadFileToString(dir.File("c.gz"));
  testing::WriteText(dir.File("t.gz"), bytes.substr(0, bytes.size() / 2));
  auto r = TextReader::Open(dir.File("t.gz"));
  ASSERT_TRUE(r.ok());
  std::string line;
  while ((*r)->NextLine(&line)) {
  }
  EXPECT_FALSE((*r)->status().ok());
  EXPECT_NE((*r)->status().message().find("t.gz:"), std::string::npos) << (*r)->status().message();
  EXPECT_EQ(TextReader::Open(dir.File("none")).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

TEST(TextReaderTest, DevicesFifosAndFoldersAreRefusedBeforeAnyRead) {
  testing::TempDir dir;
  EXPECT_EQ(TextReader::Open("/dev/zero").status().code(), StatusCode::kUnreadable);
  EXPECT_NE(TextReader::Open("/dev/zero").status().message().find("/dev/zero: is a character device"),
            std::string::npos);
  EXPECT_EQ(TextReader::Open(dir.path().string()).status().code(), StatusCode::kUnreadable);
  EXPECT_EQ(ReadFileToString("/dev/zero").status().code(), StatusCode::kUnreadable);
  testing::WriteText(dir.File("big.yaml"), std::string((std::size_t{1} << 20) + 1, '#'));
  const auto big = ReadFileToString(dir.File("big.yaml"), kMaxConfigFileBytes);
  EXPECT_EQ(big.status().message(), dir.File("big.yaml") + ": larger than 1 MiB");
  EXPECT_TRUE(ReadFileToString(dir.File("big.yaml")).ok());
}

}  // namespace
}  // namespace locstudio
