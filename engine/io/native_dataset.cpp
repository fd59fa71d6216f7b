// Reader of the native dataset folder (layout: native_dataset_layout.h,
// docs/formats.md). The writer is in native_dataset_writer.cpp.
#include "engine/io/native_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>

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

std::string Join(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i == 0 ? "" : ",") + fields[i];
  return out;
}

using HeaderFn = std::function<Status(const CsvRow&)>;
using RowFn = std::function<Status(const CsvRow&, SensorEvent*)>;

HeaderFn ExpectHeader(const std::string& expected) {
  return [expected](const CsvRow& row) {
    if (Join(row.fields()) == expected) return Status::Ok();
    return row.Error("expected the header '" + expected + "', got " + QuoteForMessage(Join(row.fields())));
  };
}

// Reads `count` doubles from fields first..first+count-1 named by `names`.
Status ReadDoubles(const CsvRow& row, std::size_t first, const std::vector<const char*>& names, double* values) {
  for (std::size_t k = 0; k < names.size(); ++k) LS_RETURN_IF_ERROR(row.Read(first + k, names[k], &values[k]));
  return Status::Ok();
}

// The header check and the row parser of one stream's file.
struct StreamFormat {
  HeaderFn header;
  RowFn row;
};

StreamFormat LaserFormat(const NativeDatasetHeader::Laser& laser) {
  auto max_ranges = std::make_shared<std::size_t>(0);
  StreamFormat f;
  f.header = [max_ranges](const CsvRow& row) -> Status {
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
    *max_ranges = row.size() - nl::kLaserFixedColumns;
    return Status::Ok();
  };
  f.row = [max_ranges, laser](const CsvRow& row, SensorEvent* event) -> Status {
    if (row.size() < nl::kLaserFixedColumns || row.size() > nl::kLaserFixedColumns + *max_ranges) {
      return row.Error("expected " + std::to_string(nl::kLaserFixedColumns) + " to " +
                       std::to_string(nl::kLaserFixedColumns + *max_ranges) + " fields (" + nl::kLaserFixedHeader +
                       ", then up to " + std::to_string(*max_ranges) + " ranges as the header names), got " +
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
    *event = std::move(s);
    return Status::Ok();
  };
  return f;
}

StreamFormat OdometryFormat() {
  return {ExpectHeader(nl::kOdometryHeader), [](const CsvRow& row, SensorEvent* event) -> Status {
            LS_RETURN_IF_ERROR(row.ExpectSize(6, nl::kOdometryHeader));
            Odometry o;
            double v[5];
            LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &o.stamp));
            LS_RETURN_IF_ERROR(ReadDoubles(row, 1, {"x", "y", "yaw", "v", "omega"}, v));
            o.T_odom_base = Pose2(v[0], v[1], v[2]);
            o.v_mps = v[3];
            o.omega_rps = v[4];
            *event = o;
            return Status::Ok();
          }};
}

StreamFormat ImuFormat() {
  return {ExpectHeader(nl::kImuHeader), [](const CsvRow& row, SensorEvent* event) -> Status {
            LS_RETURN_IF_ERROR(row.ExpectSize(8, nl::kImuHeader));
            Imu imu;
            double v[6];
            LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &imu.stamp));
            LS_RETURN_IF_ERROR(ReadDoubles(row, 1, {"gx", "gy", "gz", "ax", "ay", "az"}, v));
            LS_RETURN_IF_ERROR(row.Read(7, "has_gyro", &imu.has_gyro));
            imu.gyro_rps = Eigen::Vector3d(v[0], v[1], v[2]);
            imu.accel_mps2 = Eigen::Vector3d(v[3], v[4], v[5]);
            *event = imu;
            return Status::Ok();
          }};
}

StreamFormat GroundTruthFormat() {
  return {ExpectHeader(nl::kGroundTruthHeader), [](const CsvRow& row, SensorEvent* event) -> Status {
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
            *event = gt;
            return Status::Ok();
          }};
}

StreamFormat RgbdFormat(const fs::path& folder) {
  const ImageLoader loader = MakeFileImageLoader();
  const auto resolve = [folder](const std::string& file) {
    if (file.empty()) return file;
    const fs::path p(file);
    return (p.is_absolute() ? p : folder / p).string();
  };
  return {ExpectHeader(nl::kRgbdHeader), [loader, resolve](const CsvRow& row, SensorEvent* event) -> Status {
            LS_RETURN_IF_ERROR(row.ExpectSize(4, nl::kRgbdHeader));
            RgbdFrame f;
            LS_RETURN_IF_ERROR(row.Read(0, "stamp_ns", &f.stamp));
            LS_RETURN_IF_ERROR(row.Read(1, "depth_stamp_ns", &f.depth_stamp));
            f.rgb_path = resolve(row.field(2));
            f.depth_path = resolve(row.field(3));
            f.SetLoader(loader);
            *event = std::move(f);
            return Status::Ok();
          }};
}

// One CSV file read a row at a time: blank lines and '#' comments are
// skipped, the first other line is the header, each further one an event
// (`head`, the next one the stream gives).
class CsvEvents {
 public:
  CsvEvents(std::string name, std::string path) : name_(std::move(name)), path_(std::move(path)) {}

  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  bool open() const { return reader_ != nullptr; }
  bool has_head() const { return head_.has_value(); }
  SensorEvent& head() { return *head_; }
  Timestamp head_stamp() const { return StampOf(*head_); }
  long head_line() const { return head_line_; }
  std::size_t taken() const { return taken_; }
  double bytes() const { return bytes_; }
  double Fraction() const { return reader_ ? reader_->Fraction() : 1.0; }

  // Opens the file, checks its header and reads the first event.
  Status Open(StreamFormat format, long max_lines) {
    format_ = std::move(format);
    LS_ASSIGN_OR_RETURN(reader_, TextReader::Open(path_, max_lines));
    std::error_code ec;
    bytes_ = static_cast<double>(fs::file_size(path_, ec));
    LS_ASSIGN_OR_RETURN(const std::optional<CsvRow> header, NextRow());
    if (!header) return ParseError(path_, reader_->line_number(), "expected a header line, got an empty file");
    LS_RETURN_IF_ERROR(format_.header(*header));
    return Advance();
  }

  // Moves the head out and reads the next row into it.
  Status Take(SensorEvent* out) {
    *out = std::move(*head_);
    ++taken_;
    return Advance();
  }

 private:
  Expected<std::optional<CsvRow>> NextRow() {
    while (reader_->NextLine(&line_)) {
      const std::string_view trimmed = TrimWhitespace(line_);
      if (trimmed.empty() || trimmed.front() == '#') continue;
      LS_ASSIGN_OR_RETURN(CsvRow row, CsvRow::Parse(line_, path_, reader_->line_number()));
      return std::optional<CsvRow>(std::move(row));
    }
    LS_RETURN_IF_ERROR(reader_->status());
    return std::optional<CsvRow>();
  }

  // Each file holds its stream in time order: the merge takes the heads.
  Status Advance() {
    LS_ASSIGN_OR_RETURN(const std::optional<CsvRow> row, NextRow());
    if (!row) {
      head_.reset();
      return Status::Ok();
    }
    SensorEvent event;
    LS_RETURN_IF_ERROR(format_.row(*row, &event));
    const Timestamp stamp = StampOf(event);
    if (rows_ > 0 && stamp < last_stamp_) {
      return row->Error("expected rows in time order, got stamp_ns " + std::to_string(stamp) + " after " +
                        std::to_string(last_stamp_) + " (line " + std::to_string(head_line_) + ")");
    }
    ++rows_;
    last_stamp_ = stamp;
    head_ = std::move(event);
    head_line_ = row->line();
    return Status::Ok();
  }

  std::string name_, path_;
  StreamFormat format_;
  std::unique_ptr<TextReader> reader_;
  std::string line_;
  std::optional<SensorEvent> head_;
  long head_line_ = 0;  // of the row read last (the head's, while there is one)
  Timestamp last_stamp_ = 0;
  std::size_t rows_ = 0;
  std::size_t taken_ = 0;
  double bytes_ = 0.0;
};

// The folder as a stream: the files' heads merged as event_order.csv lists
// them, else by (stamp, stream rank) with each file's order kept.
class NativeDatasetStream final : public SensorStream {
 public:
  static Expected<std::unique_ptr<NativeDatasetStream>> Open(const std::string& folder,
                                                             const NativeDatasetStreamOptions& options);

  const SensorLogInfo& info() const override { return info_; }
  const Status& status() const override { return status_; }
  double Fraction() const override;
  const SensorEvent* Next() override { return NextEvent(); }
  // Next(), movable from.
  SensorEvent* NextEvent();

 private:
  Status OpenStreams(const fs::path& dir, const NativeDatasetHeader& header, const std::string& yaml_path,
                     const NativeDatasetStreamOptions& options);
  // The stream the next event comes from (streams_.size() at the end).
  Expected<std::size_t> PickByOrder();
  std::size_t PickByStamp() const;
  Status CheckOrderComplete();

  SensorLogInfo info_;
  std::vector<CsvEvents> streams_;
  std::vector<bool> wanted_;  // by stream: its kind passes options.kinds
  std::unique_ptr<TextReader> order_;
  std::string order_path_;
  std::string line_;
  Timestamp last_ = std::numeric_limits<Timestamp>::min();
  std::string last_where_;
  SensorEvent current_;
  Status status_;
};

bool KindWanted(unsigned kinds, SensorKind kind) { return (kinds & (1u << static_cast<unsigned>(kind))) != 0; }

Status NativeDatasetStream::OpenStreams(const fs::path& dir, const NativeDatasetHeader& header,
                                        const std::string& yaml_path, const NativeDatasetStreamOptions& options) {
  std::vector<std::string> sensors;
  for (const auto& l : header.lasers) sensors.push_back(l.sensor);
  for (const auto& name : nl::StreamNames(sensors)) streams_.emplace_back(name, (dir / (name + ".csv")).string());
  const std::size_t n_lasers = header.lasers.size();
  std::error_code ec;
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    const SensorKind kind = i < n_lasers        ? SensorKind::kLaserScan
                            : i == n_lasers     ? SensorKind::kOdometry
                            : i == n_lasers + 1 ? SensorKind::kImu
                            : i == n_lasers + 2 ? SensorKind::kRgbd
                                                : SensorKind::kGroundTruth;
    wanted_.push_back(KindWanted(options.kinds, kind));
    if (i < n_lasers && !fs::exists(streams_[i].path(), ec)) {
      return ParseError(
          yaml_path, header.lasers[i].line,
          "laser '" + sensors[i] + "': expected its scans in " + nl::LaserFile(sensors[i]) + ", which does not exist");
    }
    // The other files are optional (a hand-made dataset may have only some).
    if (!wanted_.back() || !fs::exists(streams_[i].path(), ec)) continue;
    const StreamFormat format = i < n_lasers        ? LaserFormat(header.lasers[i])
                                : i == n_lasers     ? OdometryFormat()
                                : i == n_lasers + 1 ? ImuFormat()
                                : i == n_lasers + 2 ? RgbdFormat(dir)
                                                    : GroundTruthFormat();
    LS_RETURN_IF_ERROR(streams_[i].Open(format, options.max_lines));
  }
  return Status::Ok();
}

Expected<std::unique_ptr<NativeDatasetStream>> NativeDatasetStream::Open(const std::string& folder,
                                                                         const NativeDatasetStreamOptions& options) {
  const fs::path dir(folder);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return NotFound(folder + ": no such folder (expected a locstudio dataset)");
  const std::string yaml_path = (dir / nl::kYamlFile).string();
  LS_ASSIGN_OR_RETURN(const std::string yaml, ReadFileToString(yaml_path, kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(const NativeDatasetHeader header, ParseNativeDatasetYaml(yaml, yaml_path));
  std::unique_ptr<NativeDatasetStream> s(new NativeDatasetStream());
  s->info_.name = header.name;
  s->info_.source = folder;
  s->info_.params = header.params;
  s->info_.extrinsics = header.extrinsics;
  s->info_.has_camera = header.has_camera;
  s->info_.camera = header.camera;
  LS_RETURN_IF_ERROR(s->OpenStreams(dir, header, yaml_path, options));
  const fs::path order_path = dir / nl::kEventOrderFile;
  if (fs::exists(order_path, ec)) {
    s->order_path_ = order_path.string();
    LS_ASSIGN_OR_RETURN(s->order_, TextReader::Open(s->order_path_, options.max_lines));
    bool seen_header = false;
    while (!seen_header && s->order_->NextLine(&s->line_)) {
      const std::string_view trimmed = TrimWhitespace(s->line_);
      if (trimmed.empty() || trimmed.front() == '#') continue;
      LS_ASSIGN_OR_RETURN(const CsvRow row, CsvRow::Parse(s->line_, s->order_path_, s->order_->line_number()));
      LS_RETURN_IF_ERROR(ExpectHeader(nl::kEventOrderHeader)(row));
      seen_header = true;
    }
    LS_RETURN_IF_ERROR(s->order_->status());
    if (!seen_header) {
      return ParseError(s->order_path_, s->order_->line_number(), "expected a header line, got an empty file");
    }
  }
  return s;
}

double NativeDatasetStream::Fraction() const {
  double total = 0.0, read = 0.0;
  for (const auto& st : streams_) {
    total += st.bytes();
    read += st.bytes() * st.Fraction();
  }
  return total > 0.0 ? read / total : 1.0;
}

std::size_t NativeDatasetStream::PickByStamp() const {
  std::size_t best = streams_.size();
  for (std::size_t s = 0; s < streams_.size(); ++s) {
    if (!streams_[s].has_head()) continue;
    if (best == streams_.size() || streams_[s].head_stamp() < streams_[best].head_stamp()) best = s;
  }
  return best;
}

Status NativeDatasetStream::CheckOrderComplete() {
  for (auto& st : streams_) {
    if (!st.has_head()) continue;
    // Count what the file holds beyond the listed events, for the message.
    std::size_t listed = st.taken();
    SensorEvent skip;
    while (st.has_head()) LS_RETURN_IF_ERROR(st.Take(&skip));
    return ParseError(order_path_, 0,
                      "expected " + std::to_string(st.taken()) + " '" + st.name() + "' events, as " + st.path() +
                          " holds, got " + std::to_string(listed));
  }
  return Status::Ok();
}

Expected<std::size_t> NativeDatasetStream::PickByOrder() {
  std::vector<std::string> names;
  for (const auto& st : streams_) names.push_back(st.name());
  while (order_->NextLine(&line_)) {
    const std::string_view trimmed = TrimWhitespace(line_);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    LS_ASSIGN_OR_RETURN(const CsvRow row, CsvRow::Parse(line_, order_path_, order_->line_number()));
    LS_RETURN_IF_ERROR(row.ExpectSize(1, nl::kEventOrderHeader));
    const auto it = std::find(names.begin(), names.end(), row.field(0));
    if (it == names.end()) {
      return row.Error("expected a stream name (" + Join(names) + "), got " + QuoteForMessage(row.field(0)));
    }
    const auto s = static_cast<std::size_t>(it - names.begin());
    if (!wanted_[s]) continue;
    CsvEvents& st = streams_[s];
    if (!st.has_head()) {
      return row.Error("expected at most " + std::to_string(st.taken()) + " '" + st.name() + "' events, as " +
                       st.path() + " holds, got more");
    }
    const Timestamp t = st.head_stamp();
    if (t < last_) {
      return row.Error("expected events in time order, got the event of " + st.path() + ":" +
                       std::to_string(st.head_line()) + " (" + std::to_string(t) + " ns) after the one of " +
                       last_where_ + " (" + std::to_string(last_) + " ns)");
    }
    last_ = t;
    last_where_ = st.path() + ":" + std::to_string(st.head_line());
    return s;
  }
  LS_RETURN_IF_ERROR(order_->status());
  LS_RETURN_IF_ERROR(CheckOrderComplete());
  return streams_.size();
}

SensorEvent* NativeDatasetStream::NextEvent() {
  if (!status_.ok()) return nullptr;
  std::size_t s = streams_.size();
  if (order_) {
    auto picked = PickByOrder();
    if (!picked.ok()) {
      status_ = picked.status();
      return nullptr;
    }
    s = *picked;
  } else {
    s = PickByStamp();
  }
  if (s == streams_.size()) return nullptr;
  status_ = streams_[s].Take(&current_);
  return status_.ok() ? &current_ : nullptr;
}

}  // namespace

Expected<std::unique_ptr<SensorStream>> OpenNativeDatasetStream(const std::string& folder,
                                                                const NativeDatasetStreamOptions& options) {
  LS_ASSIGN_OR_RETURN(auto stream, NativeDatasetStream::Open(folder, options));
  return std::unique_ptr<SensorStream>(std::move(stream));
}

Expected<SensorLog> ReadNativeDataset(const std::string& folder, const ProgressFn& progress) {
  NativeDatasetStreamOptions options;
  options.max_lines = TextReader::kMaxLines;  // held whole: the line cap guards memory
  ReportProgress(progress, 0.0, "reading dataset");
  LS_ASSIGN_OR_RETURN(auto stream, NativeDatasetStream::Open(folder, options));
  SensorLog log;
  std::size_t n = 0;
  while (SensorEvent* e = stream->NextEvent()) {
    log.Add(std::move(*e));
    if ((++n & 4095) == 0) ReportProgress(progress, stream->Fraction(), "reading dataset");
  }
  LS_RETURN_IF_ERROR(stream->status());
  static_cast<SensorLogInfo&>(log) = stream->info();
  ReportProgress(progress, 1.0, "dataset read");
  return log;
}

}  // namespace locstudio
