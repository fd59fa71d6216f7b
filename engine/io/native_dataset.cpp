// Reader of the native dataset folder (layout: native_dataset_layout.h,
// docs/formats.md). The writer is in native_dataset_writer.cpp.
#include "engine/io/native_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <tuple>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/io/csv_row.h"
#include "engine/io/image_io.h"
#include "engine/io/native_dataset_layout.h"
#include "engine/io/native_dataset_yaml.h"
#include "engine/io/text_reader.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
namespace nl = native_layout;

using RowFn = std::function<Status(const CsvRow&)>;

// The events of one file, with the line each came from.
struct Stream {
  std::string name;  // as event_order.csv lists it
  std::string path;
  std::vector<SensorEvent> events;
  std::vector<long> lines;

  void Push(SensorEvent event, const CsvRow& row) {
    events.push_back(std::move(event));
    lines.push_back(row.line());
  }
};

std::string Join(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i == 0 ? "" : ",") + fields[i];
  return out;
}

// Reads a CSV stream: blank lines and '#' comments are skipped, the first
// other line goes to `header`, each further line to `row`.
Status ReadCsv(const std::string& path, const RowFn& header, const RowFn& row) {
  LS_ASSIGN_OR_RETURN(auto reader, TextReader::Open(path));
  std::string line;
  bool seen_header = false;
  while (reader->NextLine(&line)) {
    const std::string_view trimmed = TrimWhitespace(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    LS_ASSIGN_OR_RETURN(const CsvRow fields, CsvRow::Parse(line, path, reader->line_number()));
    LS_RETURN_IF_ERROR(seen_header ? row(fields) : header(fields));
    seen_header = true;
  }
  LS_RETURN_IF_ERROR(reader->status());
  if (!seen_header) return ParseError(path, reader->line_number(), "expected a header line, got an empty file");
  return Status::Ok();
}

RowFn ExpectHeader(const std::string& expected) {
  return [expected](const CsvRow& row) {
    if (Join(row.fields()) == expected) return Status::Ok();
    return row.Error("expected the header '" + expected + "', got " + QuoteForMessage(Join(row.fields())));
  };
}

Status ReadLaser(const NativeDatasetHeader::Laser& laser, Stream* out) {
  std::size_t max_ranges = 0;
  const auto header = [&](const CsvRow& row) -> Status {
    const std::string fixed = Join(
        {row.fields().begin(), row.fields().begin() + static_cast<long>(std::min(row.size(), nl::kLaserFixedColumns))});
    bool ok = fixed == nl::kLaserFixedHeader;
    for (std::size_t i = nl::kLaserFixedColumns; ok && i < row.size(); ++i) {
      ok = row.field(i) == "r" + std::to_string(i - nl::kLaserFixedColumns);
    }
    if (!ok) {
      return row.Error(std::string("expected the header '") + nl::kLaserFixedHeader + ",r0,r1,...', got " +
                       QuoteForMessage(Join(row.fields())));
    }
    max_ranges = row.size() - nl::kLaserFixedColumns;
    return Status::Ok();
  };
  const auto scan_row = [&](const CsvRow& row) -> Status {
    if (row.size() < nl::kLaserFixedColumns || row.size() > nl::kLaserFixedColumns + max_ranges) {
      return row.Error("expected " + std::to_string(nl::kLaserFixedColumns) + " to " +
                       std::to_string(nl::kLaserFixedColumns + max_ranges) + " fields (" + nl::kLaserFixedHeader +
                       ", then up to " + std::to_string(max_ranges) + " ranges as the header names), got " +
                       std::to_string(row.size()));
    }
    LaserScan s;
    s.sensor = laser.sensor;
    s.T_base_laser = laser.T_base_laser;
    double odom[3];
    LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &s.stamp));
    LS_RETURN_IF_ERROR(row.Read(1, "angle_min", &s.angle_min_rad));
    LS_RETURN_IF_ERROR(row.Read(2, "angle_increment", &s.angle_increment_rad));
    LS_RETURN_IF_ERROR(row.Read(3, "range_min", &s.range_min_m));
    LS_RETURN_IF_ERROR(row.Read(4, "range_max", &s.range_max_m));
    LS_RETURN_IF_ERROR(row.Read(5, "has_odom", &s.has_odom_pose));
    LS_RETURN_IF_ERROR(row.Read(6, "odom_x", &odom[0]));
    LS_RETURN_IF_ERROR(row.Read(7, "odom_y", &odom[1]));
    LS_RETURN_IF_ERROR(row.Read(8, "odom_yaw", &odom[2]));
    s.T_odom_base = Pose2(odom[0], odom[1], odom[2]);
    s.ranges_m.resize(row.size() - nl::kLaserFixedColumns);
    for (std::size_t i = 0; i < s.ranges_m.size(); ++i) {
      LS_RETURN_IF_ERROR(row.ReadAnyFloat(nl::kLaserFixedColumns + i, "r" + std::to_string(i), &s.ranges_m[i]));
    }
    out->Push(std::move(s), row);
    return Status::Ok();
  };
  return ReadCsv(out->path, header, scan_row);
}

// Reads `count` doubles from fields first..first+count-1 named by `names`.
Status ReadDoubles(const CsvRow& row, std::size_t first, const std::vector<const char*>& names, double* values) {
  for (std::size_t k = 0; k < names.size(); ++k) LS_RETURN_IF_ERROR(row.Read(first + k, names[k], &values[k]));
  return Status::Ok();
}

Status ReadOdometry(Stream* out) {
  return ReadCsv(out->path, ExpectHeader(nl::kOdometryHeader), [&](const CsvRow& row) -> Status {
    LS_RETURN_IF_ERROR(row.ExpectSize(6, nl::kOdometryHeader));
    Odometry o;
    double v[5];
    LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &o.stamp));
    LS_RETURN_IF_ERROR(ReadDoubles(row, 1, {"x", "y", "yaw", "v", "omega"}, v));
    o.T_odom_base = Pose2(v[0], v[1], v[2]);
    o.v_mps = v[3];
    o.omega_rps = v[4];
    out->Push(std::move(o), row);
    return Status::Ok();
  });
}

Status ReadImu(Stream* out) {
  return ReadCsv(out->path, ExpectHeader(nl::kImuHeader), [&](const CsvRow& row) -> Status {
    LS_RETURN_IF_ERROR(row.ExpectSize(8, nl::kImuHeader));
    Imu imu;
    double v[6];
    LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &imu.stamp));
    LS_RETURN_IF_ERROR(ReadDoubles(row, 1, {"gx", "gy", "gz", "ax", "ay", "az"}, v));
    LS_RETURN_IF_ERROR(row.Read(7, "has_gyro", &imu.has_gyro));
    imu.gyro_rps = Eigen::Vector3d(v[0], v[1], v[2]);
    imu.accel_mps2 = Eigen::Vector3d(v[3], v[4], v[5]);
    out->Push(std::move(imu), row);
    return Status::Ok();
  });
}

Status ReadGroundTruth(Stream* out) {
  return ReadCsv(out->path, ExpectHeader(nl::kGroundTruthHeader), [&](const CsvRow& row) -> Status {
    LS_RETURN_IF_ERROR(row.ExpectSize(8, nl::kGroundTruthHeader));
    GroundTruthPose gt;
    double v[7];
    LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &gt.stamp));
    LS_RETURN_IF_ERROR(ReadDoubles(row, 1, {"x", "y", "z", "qx", "qy", "qz", "qw"}, v));
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) {
      return row.Error("expected a non-zero quaternion qx,qy,qz,qw, got a norm of " + FormatShortest(q.norm()));
    }
    gt.T_world_base = Pose3(q, Eigen::Vector3d(v[0], v[1], v[2]));
    out->Push(std::move(gt), row);
    return Status::Ok();
  });
}

Status ReadRgbd(const fs::path& folder, Stream* out) {
  const ImageLoader loader = MakeFileImageLoader();
  const auto resolve = [&](const std::string& file) {
    if (file.empty()) return file;
    const fs::path p(file);
    return (p.is_absolute() ? p : folder / p).string();
  };
  return ReadCsv(out->path, ExpectHeader(nl::kRgbdHeader), [&](const CsvRow& row) -> Status {
    LS_RETURN_IF_ERROR(row.ExpectSize(4, nl::kRgbdHeader));
    RgbdFrame f;
    LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &f.stamp));
    LS_RETURN_IF_ERROR(row.Read(1, "depth_stamp_ns", &f.depth_stamp));
    f.rgb_path = resolve(row.field(2));
    f.depth_path = resolve(row.field(3));
    f.SetLoader(loader);
    out->Push(std::move(f), row);
    return Status::Ok();
  });
}

// event_order.csv: the stream of each event in log order. Returns, per event,
// (stream index, index within the stream).
Expected<std::vector<std::pair<std::size_t, std::size_t>>> ReadEventOrder(const std::string& path,
                                                                          const std::vector<Stream>& streams) {
  std::vector<std::pair<std::size_t, std::size_t>> order;
  std::vector<std::size_t> next(streams.size(), 0);
  Timestamp last = std::numeric_limits<Timestamp>::min();
  std::string last_where;
  std::vector<std::string> names;
  for (const auto& st : streams) names.push_back(st.name);
  const auto order_row = [&](const CsvRow& row) -> Status {
    LS_RETURN_IF_ERROR(row.ExpectSize(1, nl::kEventOrderHeader));
    const auto it = std::find(names.begin(), names.end(), row.field(0));
    if (it == names.end()) {
      return row.Error("expected a stream name (" + Join(names) + "), got " + QuoteForMessage(row.field(0)));
    }
    const Stream& st = streams[static_cast<std::size_t>(it - names.begin())];
    std::size_t& i = next[static_cast<std::size_t>(it - names.begin())];
    if (i >= st.events.size()) {
      return row.Error("expected at most " + std::to_string(st.events.size()) + " '" + st.name + "' events, as " +
                       st.path + " holds, got more");
    }
    const Timestamp t = StampOf(st.events[i]);
    if (t < last) {
      return row.Error("expected events in time order, got the event of " + st.path + ":" +
                       std::to_string(st.lines[i]) + " (" + std::to_string(t) + " ns) after the one of " + last_where +
                       " (" + std::to_string(last) + " ns)");
    }
    last = t;
    last_where = st.path + ":" + std::to_string(st.lines[i]);
    order.emplace_back(static_cast<std::size_t>(it - names.begin()), i++);
    return Status::Ok();
  };
  LS_RETURN_IF_ERROR(ReadCsv(path, ExpectHeader(nl::kEventOrderHeader), order_row));
  for (std::size_t s = 0; s < streams.size(); ++s) {
    if (next[s] != streams[s].events.size()) {
      return ParseError(path, 0,
                        "expected " + std::to_string(streams[s].events.size()) + " '" + names[s] + "' events, as " +
                            streams[s].path + " holds, got " + std::to_string(next[s]));
    }
  }
  return order;
}

}  // namespace

Expected<SensorLog> ReadNativeDataset(const std::string& folder, const ProgressFn& progress) {
  const fs::path dir(folder);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return NotFound(folder + ": no such folder (expected a locstudio dataset)");
  const std::string yaml_path = (dir / nl::kYamlFile).string();
  LS_ASSIGN_OR_RETURN(const std::string yaml, ReadFileToString(yaml_path, kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(const NativeDatasetHeader header, ParseNativeDatasetYaml(yaml, yaml_path));

  // One stream per file, in merge rank order.
  std::vector<std::string> sensors;
  for (const auto& l : header.lasers) sensors.push_back(l.sensor);
  std::vector<Stream> streams;
  for (const auto& name : nl::StreamNames(sensors)) streams.push_back({name, (dir / (name + ".csv")).string(), {}, {}});
  const std::size_t n_lasers = header.lasers.size();
  const double steps = static_cast<double>(streams.size() + 1);
  for (std::size_t i = 0; i < n_lasers; ++i) {
    ReportProgress(progress, static_cast<double>(i) / steps, "reading laser scans");
    if (!fs::exists(streams[i].path, ec)) {
      return ParseError(
          yaml_path, header.lasers[i].line,
          "laser '" + sensors[i] + "': expected its scans in " + nl::LaserFile(sensors[i]) + ", which does not exist");
    }
    LS_RETURN_IF_ERROR(ReadLaser(header.lasers[i], &streams[i]));
  }
  ReportProgress(progress, static_cast<double>(n_lasers) / steps, "reading odometry, imu, rgbd, ground truth");
  // These files are optional (a hand-made dataset may have only some).
  Stream* odometry = &streams[n_lasers];
  Stream* imu = &streams[n_lasers + 1];
  Stream* rgbd = &streams[n_lasers + 2];
  Stream* ground_truth = &streams[n_lasers + 3];
  if (fs::exists(odometry->path, ec)) LS_RETURN_IF_ERROR(ReadOdometry(odometry));
  if (fs::exists(imu->path, ec)) LS_RETURN_IF_ERROR(ReadImu(imu));
  if (fs::exists(rgbd->path, ec)) LS_RETURN_IF_ERROR(ReadRgbd(dir, rgbd));
  if (fs::exists(ground_truth->path, ec)) LS_RETURN_IF_ERROR(ReadGroundTruth(ground_truth));

  // Merge: as event_order.csv lists them, else by (stamp, stream rank) with
  // each stream's own order kept.
  std::vector<std::pair<std::size_t, std::size_t>> order;
  const fs::path order_path = dir / nl::kEventOrderFile;
  if (fs::exists(order_path, ec)) {
    LS_ASSIGN_OR_RETURN(order, ReadEventOrder(order_path.string(), streams));
  } else {
    for (std::size_t s = 0; s < streams.size(); ++s) {
      for (std::size_t i = 0; i < streams[s].events.size(); ++i) order.emplace_back(s, i);
    }
    std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
      return std::make_pair(StampOf(streams[a.first].events[a.second]), a.first) <
             std::make_pair(StampOf(streams[b.first].events[b.second]), b.first);
    });
  }
  SensorLog log;
  for (const auto& [s, i] : order) log.Add(std::move(streams[s].events[i]));
  log.name = header.name;
  log.source = folder;
  log.params = header.params;
  log.extrinsics = header.extrinsics;
  log.has_camera = header.has_camera;
  log.camera = header.camera;
  ReportProgress(progress, 1.0, "dataset read");
  return log;
}

}  // namespace locstudio
