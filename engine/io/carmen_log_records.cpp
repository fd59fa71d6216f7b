#include "engine/io/carmen_log_records.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "engine/core/parse.h"

namespace locstudio::carmen_internal {

namespace {

// Reads the fields of one line in order; the first error sticks.
class Cursor {
 public:
  Cursor(const TextReader& reader, std::vector<std::string_view> tokens)
      : reader_(reader), tokens_(std::move(tokens)) {}
  const Status& status() const { return status_; }
  bool ok() const { return status_.ok(); }
  std::size_t remaining() const { return tokens_.size() - next_; }

  void Fail(const std::string& what) {
    if (ok()) status_ = reader_.Error(std::string(tokens_[0]) + ": " + what);
  }
  std::string_view Next() {
    if (!ok()) return {};
    if (next_ >= tokens_.size()) {
      Fail("line ends early after " + std::to_string(tokens_.size()) + " fields");
      return {};
    }
    return tokens_[next_++];
  }
  double Number(const char* field, double lo = -std::numeric_limits<double>::infinity(),
                double hi = std::numeric_limits<double>::infinity(), long index = -1) {
    const std::string_view t = Next();
    if (!ok()) return 0.0;
    const std::optional<double> v = ParseDouble(t);
    if (!v || *v < lo || *v > hi) {
      std::string what = field;
      if (index >= 0) what += " " + std::to_string(index);
      what += std::isinf(lo) ? ": expected a number" : ": expected a number in [" + Num(lo) + ", " + Num(hi) + "]";
      Fail(what + ", got '" + ShowToken(t) + "'");
      return 0.0;
    }
    return *v;
  }
  // A count of items that follow; never more than the line holds (a count
  // of 1e12 is an error, not an allocation).
  std::size_t Count(const char* field) {
    const std::string_view t = Next();
    if (!ok()) return 0;
    const std::optional<long long> v = ParseInt(t);
    if (!v || *v < 0 || static_cast<unsigned long long>(*v) > remaining()) {
      Fail(std::string(field) + ": expected a count between 0 and " + std::to_string(remaining()) +
           " (the fields left on the line), got '" + ShowToken(t) + "'");
      return 0;
    }
    return static_cast<std::size_t>(*v);
  }
  void ExpectTotal(std::size_t total, const std::string& why) {
    if (ok() && tokens_.size() != total) {
      Fail("expected " + std::to_string(total) + " fields " + why + ", got " + std::to_string(tokens_.size()));
    }
  }
  Pose2 Pose(const char* field) {
    const double x = Number(field), y = Number(field), th = Number(field);
    return {x, y, th};
  }
  // The logger timestamp (last field), and whether it is printed too coarsely to use.
  Timestamp Stamp(bool* coarse) {
    const std::string_view t = Next();
    if (!ok()) return 0;
    const std::optional<Timestamp> s = ParseSeconds(t);
    if (!s) {
      Fail("logger timestamp: expected seconds, got '" + ShowToken(t) + "'");
      return 0;
    }
    const std::size_t e = t.find_first_of("eE");
    const std::string_view mantissa = t.substr(0, e);
    const std::size_t dot = mantissa.find('.');
    const long long decimals = dot == std::string_view::npos ? 0 : static_cast<long long>(mantissa.size() - dot - 1);
    const long long exponent = e == std::string_view::npos ? 0 : ParseInt(t.substr(e + 1)).value_or(0);
    *coarse = exponent - decimals > 0;  // quantum 10^(exponent - decimals) s
    return *s;
  }
  void Skip(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) Next();
  }

 private:
  static std::string Num(double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
  }
  const TextReader& reader_;
  std::vector<std::string_view> tokens_;
  std::size_t next_ = 1;
  Status status_;
};

void ReadRanges(Cursor& c, std::size_t n, LaserScan* scan) {
  if (!c.ok()) return;
  scan->ranges_m.reserve(n);
  for (std::size_t i = 0; i < n && c.ok(); ++i) {
    scan->ranges_m.push_back(static_cast<float>(c.Number("range", 0.0, kMaxRangeM, static_cast<long>(i))));
  }
}

// FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_ts host logger_ts
void ParseOldLaser(Cursor& c, Record* r) {
  const std::size_t n = c.Count("number of readings");
  c.ExpectTotal(n + 11, "for " + std::to_string(n) + " readings");
  ReadRanges(c, n, &r->scan);
  r->laser_pose = c.Pose("laser pose");
  r->odom.T_odom_base = c.Pose("odometry pose");
  c.Skip(2);  // ipc timestamp, host
  r->raw_stamp = c.Stamp(&r->coarse_stamp);
}

// ROBOTLASER1 type start fov res max_range accuracy remission_mode n [r] m [rem]
//   laser(x y theta) robot(x y theta) tv rv fwd_safety side_safety turn_axis ipc_ts host logger_ts
void ParseRobotLaser(Cursor& c, Record* r) {
  c.Skip(1);  // laser type
  r->scan.angle_min_rad = static_cast<float>(c.Number("start angle", -kMaxAngleRad, kMaxAngleRad));
  c.Number("field of view");
  r->scan.angle_increment_rad = static_cast<float>(c.Number("angular resolution", -kMaxAngleRad, kMaxAngleRad));
  r->scan.range_max_m = static_cast<float>(c.Number("maximum range", 0.0, kMaxRangeM));
  c.Skip(2);  // accuracy, remission mode
  const std::size_t n = c.Count("number of readings");
  if (!c.ok() || n + 1 > c.remaining()) c.Fail("line ends before the number of remissions");
  ReadRanges(c, n, &r->scan);
  const std::size_t m = c.Count("number of remissions");
  c.ExpectTotal(24 + n + m, "for " + std::to_string(n) + " readings and " + std::to_string(m) + " remissions");
  c.Skip(m);
  r->laser_pose = c.Pose("laser pose");
  r->odom.T_odom_base = c.Pose("robot pose");
  for (const char* f : {"tv", "rv", "forward safety distance", "side safety distance", "turn axis"}) c.Number(f);
  c.Skip(2);
  r->raw_stamp = c.Stamp(&r->coarse_stamp);
  r->has_geometry = true;
}

// ODOM x y theta tv rv accel ipc_ts host logger_ts
void ParseOdom(Cursor& c, Record* r) {
  c.ExpectTotal(10, "(ODOM x y theta tv rv accel timestamp host logger_timestamp)");
  r->odom.T_odom_base = c.Pose("pose");
  r->odom.v_mps = c.Number("tv");
  r->odom.omega_rps = c.Number("rv");
  c.Number("accel");
  c.Skip(2);
  r->raw_stamp = c.Stamp(&r->coarse_stamp);
}

}  // namespace

std::string ShowToken(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 32)) s += (c >= 32 && c < 127) ? c : '?';
  return token.size() > 32 ? s + "..." : s;
}

LineWord ClassifyLine(std::string_view word) {
  LineWord w;
  if (word == "FLASER" || word == "RLASER") w.kind = LineKind::kOldLaser;
  if (word == "ROBOTLASER1" || word == "ROBOTLASER2") w.kind = LineKind::kRobotLaser;
  if (word == "ODOM") w.kind = LineKind::kOdometry;
  w.rear = word == "RLASER" || word == "ROBOTLASER2";
  return w;
}

Expected<Record> ParseRecord(const TextReader& reader, std::vector<std::string_view> tokens, LineWord word) {
  Record r;
  r.line = reader.line_number();
  r.is_laser = word.kind == LineKind::kOldLaser || word.kind == LineKind::kRobotLaser;
  r.rear = word.rear;
  Cursor c(reader, std::move(tokens));
  if (word.kind == LineKind::kOldLaser) ParseOldLaser(c, &r);
  if (word.kind == LineKind::kRobotLaser) ParseRobotLaser(c, &r);
  if (word.kind == LineKind::kOdometry) ParseOdom(c, &r);
  LS_RETURN_IF_ERROR(c.status());
  return r;
}

}  // namespace locstudio::carmen_internal
