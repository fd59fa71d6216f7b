#include "engine/io/carmen_log.h"

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "engine/core/parse.h"
#include "engine/io/carmen_log_records.h"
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

using carmen_internal::kMaxRangeM;
using carmen_internal::Record;
using carmen_internal::ShowToken;

constexpr double kDefaultRangeMaxM = 80.0;      // readlog.c: config.maximum_range = 80.0
constexpr Duration kRepairStepNs = 1'000'000;   // 1 ms after the previous stamp
constexpr Duration kSynthStepNs = 100'000'000;  // nominal 100 ms per line
constexpr double kMountTolM = 0.05;             // "laser pose = odom (+) constant" tolerance, above
constexpr double kMountTolRad = 0.02;           // the ~6 significant digits CARMEN prints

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
  Pose2 pose_field_mount;         // laser pose field = T_world_base * this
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
    return ParseError(path, param_lines.at(name),
                      "PARAM " + name + ": " + what + ", got '" + ShowToken(*param(name)) + "'");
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
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
      name.resize(name.size() - e.size());
  }
  return name;
}

std::string SkipKey(std::string_view word) {
  bool plain = word.size() <= 32;
  for (char c : word) plain = plain && ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
  return "locstudio.skipped." + (plain ? std::string(word) : std::string("other"));
}

// The lines of a log: its records in file order, its PARAM lines (values
// into the log's params, their line numbers here) and the count of skipped
// lines by their first word.
struct Lines {
  std::vector<Record> records;
  std::map<std::string, long> param_lines;
  std::map<std::string, std::size_t> skipped;
};

// Step 1: parses every line; a NEFF line marks the ODOM line right before
// it as the correction tool's anchor.
Status ReadLines(TextReader& reader, const CarmenReadOptions& options, const ProgressFn& progress, SensorLog* log,
                 Lines* out) {
  std::string line;
  while (reader.NextLine(&line)) {
    if ((reader.line_number() & 4095) == 0) ReportProgress(progress, 0.9 * reader.Fraction(), "reading CARMEN log");
    std::vector<std::string_view> tokens = SplitWhitespace(line);
    if (tokens.empty() || tokens[0].front() == '#') {
      ++out->skipped[tokens.empty() ? "locstudio.skipped.blank" : "locstudio.skipped.comment"];
      continue;
    }
    const std::string_view word = tokens[0];
    if (word == "PARAM") {
      if (tokens.size() < 3)
        return reader.Error("PARAM: expected 'PARAM name value', got " + std::to_string(tokens.size()) + " fields");
      const std::string name(tokens[1]);
      log->params[name] = std::string(tokens[2]);
      out->param_lines[name] = reader.line_number();
      continue;
    }
    std::vector<Record>& records = out->records;
    if (word == "NEFF" && !records.empty() && !records.back().is_laser &&
        records.back().line == reader.line_number() - 1) {
      records.back().anchor = true;
    }
    const carmen_internal::LineWord kind = carmen_internal::ClassifyLine(word);
    if (kind.kind == carmen_internal::LineKind::kOther || (kind.rear && !options.keep_rear_laser)) {
      ++out->skipped[SkipKey(word)];
      continue;
    }
    LS_ASSIGN_OR_RETURN(Record r, carmen_internal::ParseRecord(reader, std::move(tokens), kind));
    records.push_back(std::move(r));
  }
  return reader.status();
}

// Whether a laser's scan poses are ground truth (CarmenReadOptions::scan_poses).
bool ScanPosesAreTruth(const CarmenReadOptions& options, bool has_anchors, const LaserSetup& setup) {
  if (options.scan_poses != CarmenScanPoses::kAuto) return options.scan_poses == CarmenScanPoses::kGroundTruth;
  return has_anchors || !setup.pose_is_odometry;
}

// The scan of a laser record, its geometry completed from the laser's setup
// (FLASER lines carry none: readlog.c's guess).
LaserScan MakeScan(Record& r, Timestamp stamp, const LaserSetup& setup) {
  LaserScan scan = std::move(r.scan);
  scan.stamp = stamp;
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
  return scan;
}

// What step 3 found, for the log's bookkeeping params.
struct EventsAdded {
  bool any_truth = false;
  bool any_odometry_only = false;
  std::size_t anchors_dropped = 0;
};

// Step 3: the records as events at their fixed stamps: Odometry, and per
// scan a LaserScan and, when its poses are ground truth, a GroundTruthPose
// of the base. With `chain_odometry`, anchors are dropped and odometry is
// chained across them.
EventsAdded AddEvents(std::vector<Record>& records, const std::vector<Timestamp>& stamps, const LaserSetup& front,
                      const LaserSetup& back, bool front_truth, bool back_truth, bool chain_odometry, SensorLog* log) {
  EventsAdded added;
  OdometryChain chain;
  for (std::size_t i = 0; i < records.size(); ++i) {
    Record& r = records[i];
    if (!r.is_laser) {
      if (chain_odometry) {
        if (r.anchor) {
          chain.Reanchor(r.odom.T_odom_base);
          ++added.anchors_dropped;
          continue;
        }
        r.odom.T_odom_base = chain.Advance(r.odom.T_odom_base);
      }
      r.odom.stamp = stamps[i];
      log->Add(std::move(r.odom));
      continue;
    }
    // In re-anchored logs the scan's odometry field holds the corrected pose;
    // its raw odometry is the chain's pose at the ODOM line logged with it.
    if (chain_odometry && chain.started()) r.odom.T_odom_base = chain.pose();
    const LaserSetup& setup = r.rear ? back : front;
    GroundTruthPose gt;
    gt.stamp = stamps[i];
    gt.T_world_base = Pose3::FromPose2(r.laser_pose * setup.pose_field_mount.Inverse());
    log->Add(MakeScan(r, stamps[i], setup));
    if (r.rear ? back_truth : front_truth) {
      log->Add(gt);
      added.any_truth = true;
    } else {
      added.any_odometry_only = true;
    }
  }
  return added;
}

}  // namespace

Expected<SensorLog> ReadCarmenLog(const std::string& path, const CarmenReadOptions& options,
                                  const ProgressFn& progress) {
  LS_ASSIGN_OR_RETURN(std::unique_ptr<TextReader> reader, TextReader::Open(path));
  SensorLog log;
  log.name = LogName(path);
  log.source = path;

  // 1. Parse the lines into records and params.
  Lines lines;
  LS_RETURN_IF_ERROR(ReadLines(*reader, options, progress, &log, &lines));
  std::vector<Record>& records = lines.records;
  if (records.empty() && log.params.empty()) {
    return ParseError(path, 0, "not a CARMEN log: no FLASER, RLASER, ROBOTLASER1, ODOM or PARAM line");
  }

  // 2. Each laser's mount and range from the params or the lines; the stamps fixed.
  LS_ASSIGN_OR_RETURN(const LaserSetup front, SetupLaser(false, records, log, lines.param_lines, path));
  LS_ASSIGN_OR_RETURN(const LaserSetup back, SetupLaser(true, records, log, lines.param_lines, path));
  for (const auto& [key, count] : lines.skipped) log.params[key] = std::to_string(count);
  const std::vector<Timestamp> stamps = AssignStamps(records, &log);

  // 3. The events, with ground truth where the scan poses are ground truth.
  const bool has_anchors = std::any_of(records.begin(), records.end(), [](const Record& r) { return r.anchor; });
  const bool chain_odometry = options.raw_odometry && has_anchors;
  const EventsAdded added = AddEvents(records, stamps, front, back, ScanPosesAreTruth(options, has_anchors, front),
                                      ScanPosesAreTruth(options, has_anchors, back), chain_odometry, &log);
  if (added.any_truth) {
    log.params["locstudio.ground_truth"] =
        has_anchors ? "scan poses (corrected; odometry re-anchored at the scans)" : "scan poses";
  } else if (added.any_odometry_only) {
    log.params["locstudio.ground_truth"] = "none: the scan poses are the odometry plus the laser mount";
  }
  if (chain_odometry) {
    log.params["locstudio.odometry"] = "raw, chained over " + std::to_string(added.anchors_dropped) + " anchors";
  }
  ReportProgress(progress, 1.0, "reading CARMEN log");
  return log;
}

}  // namespace locstudio
