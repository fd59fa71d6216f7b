#include "engine/io/gt_points_io.h"

#include <cmath>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/time.h"
#include "engine/io/csv_row.h"
#include "engine/io/text_reader.h"

namespace locstudio {

namespace {

constexpr const char* kHeader = "name,stamp_s,x_m,y_m,yaw_deg";
constexpr double kDegPerRad = 180.0 / M_PI;

// Exact seconds with the fewest decimals: "12.5", "1305031102.175304", "3".
std::string ExactSeconds(Timestamp stamp) {
  std::string s = FormatSeconds(stamp, 9);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string Join(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i == 0 ? "" : ",") + fields[i];
  return out;
}

}  // namespace

Expected<std::vector<GroundTruthPoint>> ReadGtPointsCsv(const std::string& path) {
  LS_ASSIGN_OR_RETURN(auto reader, TextReader::Open(path));
  std::vector<GroundTruthPoint> points;
  std::string line;
  bool seen_header = false;
  while (reader->NextLine(&line)) {
    // A spreadsheet may save a UTF-8 byte order mark first.
    if (reader->line_number() == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string_view trimmed = TrimWhitespace(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    LS_ASSIGN_OR_RETURN(const CsvRow row, CsvRow::Parse(line, path, reader->line_number()));
    if (!seen_header) {
      if (Join(row.fields()) != kHeader) {
        return row.Error(std::string("expected the header '") + kHeader + "', got " + QuoteForMessage(line));
      }
      seen_header = true;
      continue;
    }
    LS_RETURN_IF_ERROR(row.ExpectSize(5, kHeader));
    GroundTruthPoint p;
    p.name = row.field(0);
    if (p.name.empty()) return row.Error("expected a point name in column 'name', got nothing");
    const auto stamp = ParseSeconds(row.field(1));
    if (!stamp) {
      return row.Error("expected seconds for column 'stamp_s', got " + QuoteForMessage(row.field(1)));
    }
    p.stamp = *stamp;
    LS_RETURN_IF_ERROR(row.Read(2, "x_m", &p.x_m));
    LS_RETURN_IF_ERROR(row.Read(3, "y_m", &p.y_m));
    p.has_yaw = !row.field(4).empty();
    if (p.has_yaw) {
      double yaw_deg = 0.0;
      LS_RETURN_IF_ERROR(row.Read(4, "yaw_deg", &yaw_deg));
      p.yaw_rad = yaw_deg / kDegPerRad;
    } else {
      p.yaw_rad = 0.0;
    }
    points.push_back(std::move(p));
  }
  LS_RETURN_IF_ERROR(reader->status());
  if (!seen_header)
    return ParseError(path, reader->line_number(),
                      std::string("expected the header '") + kHeader + "', got an empty file");
  return points;
}

Status WriteGtPointsCsv(const std::string& path, const std::vector<GroundTruthPoint>& points) {
  std::string out = std::string(kHeader) + "\n";
  for (const auto& p : points) {
    if (p.name.empty() || p.name.find_first_of("\r\n") != std::string::npos) {
      return InvalidArgument(path + ": ground-truth point names must be non-empty single lines, got " +
                             QuoteForMessage(p.name));
    }
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || (p.has_yaw && !std::isfinite(p.yaw_rad))) {
      return InvalidArgument(path + ": ground-truth point '" + p.name + "' has a non-finite coordinate");
    }
    out += QuoteCsvField(p.name) + "," + ExactSeconds(p.stamp) + "," + FormatShortest(p.x_m) + "," +
           FormatShortest(p.y_m) + "," + (p.has_yaw ? FormatShortest(p.yaw_rad * kDegPerRad) : "") + "\n";
  }
  return WriteFileAtomic(path, out);
}

}  // namespace locstudio
