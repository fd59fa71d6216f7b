#pragma once
// INTERNAL to engine/io: the record parsing of the CARMEN log reader
// (carmen_log.cpp). One FLASER / RLASER / ROBOTLASER1 / ROBOTLASER2 / ODOM
// line becomes a CarmenRecord, field by field as carmen_log.h lists them;
// stamps are fixed, lasers set up and events made afterwards, from all of
// a log's records.

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/io/text_reader.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio::carmen_internal {

constexpr double kMaxRangeM = 1e6;      // larger readings are malformed (and overflow a float)
constexpr double kMaxAngleRad = 100.0;  // |ROBOTLASER angle fields|, keeps float conversion defined

// What a line holds, by its first word.
enum class LineKind {
  kOldLaser,    // FLASER, RLASER
  kRobotLaser,  // ROBOTLASER1, ROBOTLASER2
  kOdometry,    // ODOM
  kOther,       // PARAM, NEFF, comments... (not a record)
};

struct LineWord {
  LineKind kind = LineKind::kOther;
  bool rear = false;  // RLASER, ROBOTLASER2
};

LineWord ClassifyLine(std::string_view word);

// One parsed FLASER / RLASER / ROBOTLASER / ODOM line, before stamps are fixed.
struct Record {
  long line = 0;
  Timestamp raw_stamp = 0;
  bool coarse_stamp = false;  // printed with a quantum > 1 s ("1.01893e+09")
  bool anchor = false;        // ODOM right before a NEFF line (correction tool's re-anchor)
  bool is_laser = false;
  bool rear = false;
  bool has_geometry = false;  // ROBOTLASER: angles and max range from the line
  LaserScan scan;
  Pose2 laser_pose;  // laser pose in the world (FLASER x y theta)
  Odometry odom;     // ODOM line, or the scan's robot/odom pose
};

// Parses the line `tokens` (tokens[0] is its word, of kind `word.kind`,
// not kOther) read by `reader` at its current line. Errors name the file,
// the line, the word and the field.
Expected<Record> ParseRecord(const TextReader& reader, std::vector<std::string_view> tokens, LineWord word);

// A token as shown in an error message: short, printable.
std::string ShowToken(std::string_view token);

}  // namespace locstudio::carmen_internal
