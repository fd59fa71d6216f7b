#include "engine/io/gt_points_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/core/file_util.h"
#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

GroundTruthPoint Point(std::string name, Timestamp stamp, double x, double y, double yaw_rad, bool has_yaw) {
  GroundTruthPoint p;
  p.name = std::move(name);
  p.stamp = stamp;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw_rad;
  p.has_yaw = has_yaw;
  return p;
}

TEST(GtPointsIo, RoundTripKeepsNamesStampsAndCoordinatesExactly) {
  testing::TempDir dir;
  const std::vector<GroundTruthPoint> points = {
      Point("X1", 1305031102175304123, 0.1 + 0.2, -1e-300, 1.0, true),
      Point("door, east \"A\"", -1500000000, 1e300, 5e-324, -M_PI, true),
      Point("#3 hash", 0, -0.0, 2.5, 0.0, false),
      Point("  padded  ", 12, 3.0, 4.0, 0.25, true),
  };
  ASSERT_TRUE(WriteGtPointsCsv(dir.File("gt.csv"), points).ok());
  auto back = ReadGtPointsCsv(dir.File("gt.csv"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& a = points[i];
    const auto& b = (*back)[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.stamp, b.stamp) << a.name;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.x_m), std::bit_cast<std::uint64_t>(b.x_m)) << a.name;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.y_m), std::bit_cast<std::uint64_t>(b.y_m)) << a.name;
    EXPECT_EQ(a.has_yaw, b.has_yaw) << a.name;
    // Degrees in the file: the conversion there and back may move the last bit.
    if (a.has_yaw) {
      EXPECT_NEAR(a.yaw_rad, b.yaw_rad, 1e-15) << a.name;
    }
  }
}

TEST(GtPointsIo, ReadsAHandWrittenSpreadsheetExport) {
  testing::TempDir dir;
  // A byte order mark, CRLF line ends, a comment, a blank line, an empty yaw.
  testing::WriteText(dir.File("gt.csv"),
                     "\xEF\xBB\xBFname,stamp_s,x_m,y_m,yaw_deg\r\n# surveyed 2024-05-02\r\n"
                     "X1, 1305031102.1753 , 3.5,-2,90\r\n\r\nX2,12,0,0,\r\n\"a, b\",1.5e1,1,1,-45\r\n");
  auto points = ReadGtPointsCsv(dir.File("gt.csv"));
  ASSERT_TRUE(points.ok()) << points.status().ToString();
  ASSERT_EQ(points->size(), 3u);
  EXPECT_EQ((*points)[0].name, "X1");
  EXPECT_EQ((*points)[0].stamp, 1305031102175300000);
  EXPECT_EQ((*points)[0].x_m, 3.5);
  EXPECT_EQ((*points)[0].y_m, -2.0);
  EXPECT_TRUE((*points)[0].has_yaw);
  EXPECT_DOUBLE_EQ((*points)[0].yaw_rad, M_PI / 2);
  EXPECT_FALSE((*points)[1].has_yaw);
  EXPECT_EQ((*points)[1].stamp, 12 * kNanosPerSecond);
  EXPECT_EQ((*points)[2].name, "a, b");
  EXPECT_EQ((*points)[2].stamp, 15 * kNanosPerSecond);
  EXPECT_DOUBLE_EQ((*points)[2].yaw_rad, -M_PI / 4);
}

TEST(GtPointsIo, WritesExactShortStamps) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteGtPointsCsv(dir.File("gt.csv"), {Point("a", 1305031102175300000, 1.5, 2, 0, false),
                                                    Point("b", 3 * kNanosPerSecond, 0, 0, M_PI / 2, true)})
                  .ok());
  EXPECT_EQ(*ReadFileToString(dir.File("gt.csv")),
            "name,stamp_s,x_m,y_m,yaw_deg\na,1305031102.1753,1.5,2,\nb,3,0,0,90\n");
}

TEST(GtPointsIo, MalformedLinesGiveErrorsWithFileAndLine) {
  testing::TempDir dir;
  const std::string path = dir.File("gt.csv");
  const auto error_of = [&](const std::string& text) {
    testing::WriteText(path, text);
    auto r = ReadGtPointsCsv(path);
    return r.ok() ? std::string("ok") : r.status().message();
  };
  const std::string header = "name,stamp_s,x_m,y_m,yaw_deg\n";
  EXPECT_EQ(error_of("name,stamp,x,y\n"),
            path + ":1: expected the header 'name,stamp_s,x_m,y_m,yaw_deg', got 'name,stamp,x,y'");
  EXPECT_EQ(error_of(header + "a,1,2,3,4\nb,1.x,2,3,4\n"),
            path + ":3: expected seconds for column 'stamp_s', got '1.x'");
  EXPECT_EQ(error_of(header + "a,1,2,3\n"), path + ":2: expected 5 fields (name,stamp_s,x_m,y_m,yaw_deg), got 4");
  EXPECT_EQ(error_of(header + "a,1,nan,3,4\n"), path + ":2: expected a finite number for column 'x_m', got 'nan'");
  EXPECT_EQ(error_of(header + ",1,2,3,4\n"), path + ":2: expected a point name in column 'name', got nothing");
  EXPECT_EQ(error_of(header + "\"a,1,2,3,4\n"), path + ":2: expected a closing '\"' in field 1");
  EXPECT_EQ(error_of(""), path + ": expected the header 'name,stamp_s,x_m,y_m,yaw_deg', got an empty file");
  EXPECT_EQ(ReadGtPointsCsv(dir.File("missing.csv")).status().code(), StatusCode::kNotFound);
}

TEST(GtPointsIo, WriterRejectsWhatTheFileCannotHold) {
  testing::TempDir dir;
  EXPECT_EQ(WriteGtPointsCsv(dir.File("a.csv"), {Point("", 0, 0, 0, 0, false)}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(WriteGtPointsCsv(dir.File("a.csv"), {Point("two\nlines", 0, 0, 0, 0, false)}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(WriteGtPointsCsv(dir.File("a.csv"), {Point("p", 0, NAN, 0, 0, false)}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.csv")));
}

TEST(GtPointsIo, FuzzedFilesGiveAValueOrAnErrorNamingTheFile) {
  testing::TempDir dir;
  const std::string path = dir.File("gt.csv");
  ASSERT_TRUE(WriteGtPointsCsv(path, {Point("X1", 1305031102175304000, 1.25, -3.5, 0.5, true),
                                      Point("corner, \"north\"", 1305031110500000000, 7, 2, 0, false),
                                      Point("X3", 1305031120000000000, 0.1 + 0.2, 1e-300, -2, true)})
                  .ok());
  const std::string valid = *ReadFileToString(path);
  int errors = 0;
  const auto variants = testing::Mutate(valid, 11, 80);
  for (const auto& m : variants) {
    testing::WriteText(path, m.text);
    auto r = ReadGtPointsCsv(path);
    if (r.ok()) continue;
    ++errors;
    EXPECT_EQ(r.status().message().rfind(path + ":", 0), 0u) << m.name << ": " << r.status().message();
  }
  EXPECT_GT(errors, static_cast<int>(variants.size()) / 4);
}

}  // namespace
}  // namespace locstudio
