#include "engine/io/carmen_log.h"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "engine/core/parse.h"
#include "engine/io/text_reader.h"

namespace locstudio {

// readlog.c carmen_laser_guess_angle_increment().
double CarmenFlaserAngleIncrement(std::size_t num_readings) {
  const std::size_t n = num_readings;
  if (n == 180 || n == 181) return M_PI / 180.0;
  if (n == 360 || n == 361) return M_PI / 360.0;
  if (n == 400 || n == 401) return M_PI / 720.0;
  return n > 1 ? M_PI / static_cast<double>(n - 1) : 0.0;
}

namespace {

constexpr double kDefaultRangeMaxM = 80.0;       // readlog.c: config.maximum_range = 80.0
constexpr double kMaxRangeM = 1e6;               // larger readings are malformed (and overflow a float)
constexpr double kMaxAngleRad = 100.0;           // |ROBOTLASER angle fields|, keeps float conversion defined
constexpr Duration kRepairStepNs = 1'000'000;    // 1 ms after the previous stamp
constexpr Duration kSynthStepNs = 100'000'000;   // nominal 100 ms per line
constexpr double kMountTolM = 0.05;              // "laser pose = odom (+) constant" tolerance, above
constexpr double kMountTolRad = 0.02;            // the ~6 significant digits CARMEN prints

// A token as shown in an error message: short, printable.
std::string Show(std::string_view t) {
  std::string s;
  for (char c : t.substr(0, 32)) s += (c >= 32 && c < 127) ? c : '?';
  return t.size() > 32 ? s + "..." : s;
}

// Chains raw odometry increments across the re-anchoring ODOM lines of
// corrected logs: an anchor moves the logged frame, not the robot.
class OdometryChain {
 public:
  bool started() const { return started_; }
  const Pose2& pose() const { return raw_; }
  void Reanchor(const Pose2& logged) {
    last_logged_ = logged;
    if (!started_) raw_ = logged;
    started_ = true;
  }
  Pose2 Advance(const Pose2& logged) {
    raw_ = started_ ? raw_ * (last_logged_.Inverse() * logged) : logged;
    last_logged_ = logged;
    started_ = true;
    return raw_;
  }

 private:
  bool started_ = false;
  Pose2 raw_;
  Pose2 last_logged_;
};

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
      Fail(what + ", got '" + Show(t) + "'");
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
      Fail(std::string(field) + ": expected a count between 0 and " + std::to_string(remaining()) + " (the fields left on the line), got '" + Show(t) + "'");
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
      Fail("logger timestamp: expected seconds, got '" + Show(t) + "'");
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

// Fixes the stamps as the header describes; returns them in record order.
std::vector<Timestamp> AssignStamps(const std::vector<Record>& records, SensorLog* log) {
  std::size_t lines = 0, usable = 0, anchors = 0, repaired = 0;
  std::optional<Timestamp> first_good;
  for (const Record& r : records) {
    if (r.anchor) continue;
    ++lines;
    if (!r.coarse_stamp && r.raw_stamp > 0) ++usable;
    if (!first_good && !r.coarse_stamp && r.raw_stamp >= 0) first_good = r.raw_stamp;
  }
  const bool synthesize = usable * 2 < lines;
  std::vector<Timestamp> out;
  out.reserve(records.size());
  Timestamp prev = first_good.value_or(0);  // lines before the first usable stamp share it
  Timestamp k = 0;
  bool started = false;
  for (const Record& r : records) {
    Timestamp s = prev;
    if (r.anchor) {
      ++anchors;
    } else if (synthesize) {
      s = k++ * kSynthStepNs;
    } else if (!r.coarse_stamp && r.raw_stamp >= prev) {
      s = r.raw_stamp;
      started = true;
    } else if (started) {
      s = prev <= std::numeric_limits<Timestamp>::max() - kRepairStepNs ? prev + kRepairStepNs : prev;
    }
    if (!r.anchor && s != r.raw_stamp) ++repaired;
    out.push_back(s);
    prev = s;
  }
  log->params["locstudio.timestamps"] = synthesize ? "synthesized" : (repaired > 0 ? "repaired" : "as_logged");
  log->params["locstudio.timestamps_repaired"] = std::to_string(repaired);
  log->params["locstudio.odom_anchors"] = std::to_string(anchors);
  return out;
}

struct LaserSetup {
  Pose2 T_base_laser;
  Pose2 pose_field_mount;  // laser pose field = T_world_base * this
  bool pose_is_odometry = false;  // the pose field is odom (+) pose_field_mount on every line
  float range_max_m = static_cast<float>(kDefaultRangeMaxM);
};

bool SamePose(const Pose2& a, const Pose2& b, double tol_m, double tol_rad) {
  return std::abs(a.x() - b.x()) <= tol_m && std::abs(a.y() - b.y()) <= tol_m &&
         std::abs(AngleDiff(a.yaw(), b.yaw())) <= tol_rad;
}

Expected<LaserSetup> SetupLaser(bool rear, const std::vector<Record>& records, const SensorLog& log,
                                const std::map<std::string, long>& param_lines, const std::string& path) {
  const std::string side = rear ? "rear" : "front";
  auto param = [&](const std::string& name) -> const std::string* {
    const auto it = log.params.find(name);
    return it == log.params.end() ? nullptr : &it->second;
  };
  auto bad = [&](const std::string& name, const std::string& what) {
    return ParseError(path, param_lines.at(name), "PARAM " + name + ": " + what + ", got '" + Show(*param(name)) + "'");
  };
  LaserSetup setup;
  if (const std::string* v = param("robot_" + side + "_laser_max")) {
    const std::optional<double> m = ParseDouble(*v);
    if (!m || *m <= 0.0 || *m > kMaxRangeM) return bad("robot_" + side + "_laser_max", "expected a range in metres");
    setup.range_max_m = static_cast<float>(*m);
  }
  const std::string pose_key = "locstudio." + side + "laser_pose";
  if (const std::string* v = param(pose_key)) {
    const auto f = SplitFields(*v, ',');
    std::optional<double> x, y, yaw;
    if (f.size() == 3) x = ParseDouble(f[0]), y = ParseDouble(f[1]), yaw = ParseDouble(f[2]);
    if (!x || !y || !yaw) return bad(pose_key, "expected 'x,y,yaw'");
    setup.T_base_laser = setup.pose_field_mount = Pose2(*x, *y, *yaw);
    return setup;
  }
  // The relation between the two poses of every line of this laser.
  std::optional<Pose2> d, first_odom;
  bool consistent = true, moved = false;
  for (const Record& r : records) {
    if (!r.is_laser || r.rear != rear) continue;
    const Pose2 di = r.odom.T_odom_base.Inverse() * r.laser_pose;
    if (!d) d = di, first_odom = r.odom.T_odom_base;
    consistent = consistent && SamePose(di, *d, kMountTolM, kMountTolRad);
    moved = moved || !SamePose(r.odom.T_odom_base, *first_odom, kMountTolM, kMountTolRad);
  }
  const bool derived = d && consistent && !SamePose(*d, Pose2(), 1e-6, 1e-6);
  setup.T_base_laser = rear ? Pose2(0.0, 0.0, M_PI) : Pose2();
  if (const std::string* v = param("robot_" + side + "laser_offset")) {
    const std::optional<double> off = ParseDouble(*v);
    if (!off) return bad("robot_" + side + "laser_offset", "expected an offset in metres");
    setup.T_base_laser = rear ? Pose2(-*off, 0.0, M_PI) : Pose2(*off, 0.0, 0.0);
  } else if (derived) {
    setup.T_base_laser = *d;
  }
  setup.pose_field_mount = d && consistent ? *d : setup.T_base_laser;
  // Only a moving laser shows that its pose field follows the odometry.
  setup.pose_is_odometry = d && consistent && moved;
  return setup;
}

std::string LogName(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* ext : {".gz", ".log", ".clf", ".txt"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) name.resize(name.size() - e.size());
  }
  return name;
}

std::string SkipKey(std::string_view word) {
  bool plain = word.size() <= 32;
  for (char c : word) plain = plain && ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
  return "locstudio.skipped." + (plain ? std::string(word) : std::string("other"));
}

}  // namespace

Expected<SensorLog> ReadCarmenLog(const std::string& path, const CarmenReadOptions& options, const ProgressFn& progress) {
  LS_ASSIGN_OR_RETURN(std::unique_ptr<TextReader> reader, TextReader::Open(path));
  SensorLog log;
  log.name = LogName(path);
  log.source = path;
  std::vector<Record> records;
  std::map<std::string, long> param_lines;
  std::map<std::string, std::size_t> skipped;
  std::string line;
  while (reader->NextLine(&line)) {
    if ((reader->line_number() & 4095) == 0) ReportProgress(progress, 0.9 * reader->Fraction(), "reading CARMEN log");
    std::vector<std::string_view> tokens = SplitWhitespace(line);
    if (tokens.empty() || tokens[0].front() == '#') {
      ++skipped[tokens.empty() ? "locstudio.skipped.blank" : "locstudio.skipped.comment"];
      continue;
    }
    const std::string_view word = tokens[0];
    if (word == "PARAM") {
      if (tokens.size() < 3) return reader->Error("PARAM: expected 'PARAM name value', got " + std::to_string(tokens.size()) + " fields");
      const std::string name(tokens[1]);
      log.params[name] = std::string(tokens[2]);
      param_lines[name] = reader->line_number();
      continue;
    }
    if (word == "NEFF" && !records.empty() && !records.back().is_laser && records.back().line == reader->line_number() - 1) {
      records.back().anchor = true;
    }
    const bool old_laser = word == "FLASER" || word == "RLASER";
    const bool robot_laser = word == "ROBOTLASER1" || word == "ROBOTLASER2";
    const bool rear = word == "RLASER" || word == "ROBOTLASER2";
    if ((!old_laser && !robot_laser && word != "ODOM") || (rear && !options.keep_rear_laser)) {
      ++skipped[SkipKey(word)];
      continue;
    }
    Record r;
    r.line = reader->line_number();
    r.is_laser = old_laser || robot_laser;
    r.rear = rear;
    Cursor c(*reader, std::move(tokens));
    if (old_laser) ParseOldLaser(c, &r);
    if (robot_laser) ParseRobotLaser(c, &r);
    if (!r.is_laser) ParseOdom(c, &r);
    LS_RETURN_IF_ERROR(c.status());
    records.push_back(std::move(r));
  }
  LS_RETURN_IF_ERROR(reader->status());
  if (records.empty() && log.params.empty()) {
    return ParseError(path, 0, "not a CARMEN log: no FLASER, RLASER, ROBOTLASER1, ODOM or PARAM line");
  }
  LS_ASSIGN_OR_RETURN(const LaserSetup front, SetupLaser(false, records, log, param_lines, path));
  LS_ASSIGN_OR_RETURN(const LaserSetup back, SetupLaser(true, records, log, param_lines, path));
  for (const auto& [key, count] : skipped) log.params[key] = std::to_string(count);

  const std::vector<Timestamp> stamps = AssignStamps(records, &log);
  const bool has_anchors = std::any_of(records.begin(), records.end(), [](const Record& r) { return r.anchor; });
  const bool chain_odometry = options.raw_odometry && has_anchors;
  auto poses_are_truth = [&](const LaserSetup& setup) {
    if (options.scan_poses != CarmenScanPoses::kAuto) return options.scan_poses == CarmenScanPoses::kGroundTruth;
    return has_anchors || !setup.pose_is_odometry;
  };
  const bool front_truth = poses_are_truth(front), back_truth = poses_are_truth(back);
  bool any_truth = false, any_odometry_only = false;
  OdometryChain chain;
  std::size_t anchors_dropped = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    Record& r = records[i];
    if (!r.is_laser) {
      if (chain_odometry) {
        if (r.anchor) {
          chain.Reanchor(r.odom.T_odom_base);
          ++anchors_dropped;
          continue;
        }
        r.odom.T_odom_base = chain.Advance(r.odom.T_odom_base);
      }
      r.odom.stamp = stamps[i];
      log.Add(std::move(r.odom));
      continue;
    }
    // In re-anchored logs the scan's odometry field holds the corrected pose;
    // its raw odometry is the chain's pose at the ODOM line logged with it.
    if (chain_odometry && chain.started()) r.odom.T_odom_base = chain.pose();
    const LaserSetup& setup = r.rear ? back : front;
    LaserScan& scan = r.scan;
    scan.stamp = stamps[i];
    scan.sensor = r.rear ? "rear" : "front";
    if (!r.has_geometry) {
      scan.angle_min_rad = static_cast<float>(-M_PI / 2.0);
      scan.angle_increment_rad = static_cast<float>(CarmenFlaserAngleIncrement(scan.ranges_m.size()));
      scan.range_max_m = setup.range_max_m;
    } else if (scan.range_max_m <= 0.0f) {
      scan.range_max_m = setup.range_max_m;
    }
    scan.T_base_laser = setup.T_base_laser;
    scan.has_odom_pose = true;
    scan.T_odom_base = r.odom.T_odom_base;
    const bool truth = r.rear ? back_truth : front_truth;
    GroundTruthPose gt;
    gt.stamp = scan.stamp;
    gt.T_world_base = Pose3::FromPose2(r.laser_pose * setup.pose_field_mount.Inverse());
    log.Add(std::move(scan));
    if (truth) {
      log.Add(gt);
      any_truth = true;
    } else {
      any_odometry_only = true;
    }
  }
  if (any_truth) {
    log.params["locstudio.ground_truth"] = has_anchors ? "scan poses (corrected; odometry re-anchored at the scans)"
                                                       : "scan poses";
  } else if (any_odometry_only) {
    log.params["locstudio.ground_truth"] = "none: the scan poses are the odometry plus the laser mount";
  }
  if (chain_odometry) log.params["locstudio.odometry"] = "raw, chained over " + std::to_string(anchors_dropped) + " anchors";
  ReportProgress(progress, 1.0, "reading CARMEN log");
  return log;
}

}  // namespace locstudio
