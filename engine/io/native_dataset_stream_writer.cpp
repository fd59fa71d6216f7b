#include "engine/io/native_dataset_stream_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string_view>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/io/native_dataset_image_queue.h"
#include "engine/io/native_dataset_layout.h"
#include "engine/io/native_dataset_rows.h"
#include "engine/io/native_dataset_staging.h"
#include "engine/io/native_dataset_yaml.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
namespace nl = native_layout;

// Rows are gathered in memory up to this many bytes, then written.
constexpr std::size_t kFlushBytes = std::size_t{1} << 20;

// A stream file being appended to: <staging>/.stream-<name> until Commit
// renames it to <staging>/<name> (over the hard link to the current
// dataset's file, which stays as it was).
class AppendFile {
 public:
  static Expected<std::unique_ptr<AppendFile>> Create(const fs::path& staging, const std::string& name,
                                                      const std::string& folder) {
    std::unique_ptr<AppendFile> f(new AppendFile());
    f->final_ = staging / name;
    f->temp_ = staging / (".stream-" + name);
    f->shown_ = (fs::path(folder) / name).string();
    ::unlink(f->temp_.c_str());
    f->fd_ = ::open(f->temp_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (f->fd_ < 0) return IoError(f->shown_ + ": cannot create the staged file: " + std::strerror(errno));
    return f;
  }
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temp_.c_str());
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  Status Append(std::string_view text) {
    buffer_ += text;
    return buffer_.size() >= kFlushBytes ? Flush() : Status::Ok();
  }

  // Replaces the first `old_bytes` bytes of the file by `header`.
  Status RewriteHeader(std::size_t old_bytes, const std::string& header) {
    LS_RETURN_IF_ERROR(Flush());
    const fs::path rewritten = temp_.string() + ".header";
    ::unlink(rewritten.c_str());
    const int out = ::open(rewritten.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (out < 0) return IoError(shown_ + ": cannot create the staged file: " + std::strerror(errno));
    Status s = WriteAll(out, header);
    std::string chunk(kFlushBytes, '\0');
    for (off_t at = static_cast<off_t>(old_bytes); s.ok();) {
      const ssize_t n = ::pread(fd_, chunk.data(), chunk.size(), at);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) s = IoError(shown_ + ": cannot read the staged file back: " + std::strerror(errno));
      if (n <= 0) break;
      s = WriteAll(out, std::string_view(chunk.data(), static_cast<std::size_t>(n)));
      at += n;
    }
    if (s.ok() && std::rename(rewritten.c_str(), temp_.c_str()) != 0) {
      s = IoError(shown_ + ": rename failed: " + std::strerror(errno));
    }
    if (!s.ok()) {
      ::close(out);
      ::unlink(rewritten.c_str());
      return s;
    }
    ::close(fd_);
    fd_ = out;
    return Status::Ok();
  }

  // Flushes the file to disk and renames it to its name.
  Status Commit() {
    LS_RETURN_IF_ERROR(Flush());
    const int fd = fd_;
    fd_ = -1;
    if (::fsync(fd) != 0 || ::close(fd) != 0) return IoError(shown_ + ": flush failed: " + std::strerror(errno));
    if (std::rename(temp_.c_str(), final_.c_str()) != 0) {
      return IoError(shown_ + ": rename failed: " + std::strerror(errno));
    }
    committed_ = true;
    AfterRename();
    return Status::Ok();
  }

 private:
  AppendFile() = default;
  Status Flush() {
    LS_RETURN_IF_ERROR(WriteAll(fd_, buffer_));
    buffer_.clear();
    return Status::Ok();
  }
  Status WriteAll(int fd, std::string_view text) const {
    while (!text.empty()) {
      const ssize_t n = ::write(fd, text.data(), text.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return IoError(shown_ + ": write failed: " + std::strerror(errno));
      text.remove_prefix(static_cast<std::size_t>(n));
    }
    return Status::Ok();
  }

  fs::path final_, temp_;
  std::string shown_;  // the file as messages name it (inside the dataset)
  std::string buffer_;
  int fd_ = -1;
  bool committed_ = false;
};

// A laser's file and how many range columns its header names.
struct LaserFile {
  std::unique_ptr<AppendFile> file;
  std::size_t header_ranges = 0;
  std::size_t header_bytes = 0;
};

}  // namespace

struct NativeDatasetStreamWriter::State {
  std::string folder;
  std::unique_ptr<PublishedOutput> output;  // removes the staging folder unless published
  NativeDatasetWriteOptions options;
  std::unique_ptr<native_internal::ImageQueue> images;  // before `output` goes

  native_internal::StreamIndex index;
  std::map<std::string, LaserFile> lasers;  // by sensor
  std::unique_ptr<AppendFile> odometry, imu, rgbd, ground_truth, event_order;
  std::set<std::string> image_names;  // every image of rgbd.csv
  std::set<std::string> sources;      // canonical paths of the added frames' image files
  std::string row;                    // the row being made
  Timestamp last_stamp = 0;
  bool any = false;
  Status error = Status::Ok();  // the first failure of Add
  bool finished = false;

  AppendFile& FileOf(const SensorEvent& event) {
    if (const auto* s = std::get_if<LaserScan>(&event)) return *lasers.at(s->sensor).file;
    if (std::holds_alternative<Odometry>(event)) return *odometry;
    if (std::holds_alternative<Imu>(event)) return *imu;
    if (std::holds_alternative<RgbdFrame>(event)) return *rgbd;
    return *ground_truth;
  }
};

NativeDatasetStreamWriter::NativeDatasetStreamWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}

NativeDatasetStreamWriter::~NativeDatasetStreamWriter() {
  if (state_->images) (void)state_->images->Close();
}

Expected<std::unique_ptr<NativeDatasetStreamWriter>> NativeDatasetStreamWriter::Open(
    const std::string& folder, const NativeDatasetWriteOptions& options) {
  auto s = std::make_unique<State>();
  s->folder = folder;
  s->options = options;
  LS_ASSIGN_OR_RETURN(s->output, PublishedOutput::Begin(folder, PublishedOutput::Start::kCopyOfCurrent));
  const fs::path staging(s->output->staging());
  std::error_code ec;
  for (const char* sub : {nl::kRgbFolder, nl::kDepthFolder}) {
    fs::create_directories(staging / sub, ec);
    if (ec) return IoError(folder + ": cannot create the dataset folder: " + ec.message());
  }
  const auto open = [&](const char* name, const char* header, std::unique_ptr<AppendFile>* file) -> Status {
    LS_ASSIGN_OR_RETURN(*file, AppendFile::Create(staging, name, folder));
    return (*file)->Append(std::string(header) + "\n");
  };
  LS_RETURN_IF_ERROR(open(nl::kOdometryFile, nl::kOdometryHeader, &s->odometry));
  LS_RETURN_IF_ERROR(open(nl::kImuFile, nl::kImuHeader, &s->imu));
  LS_RETURN_IF_ERROR(open(nl::kRgbdFile, nl::kRgbdHeader, &s->rgbd));
  LS_RETURN_IF_ERROR(open(nl::kGroundTruthFile, nl::kGroundTruthHeader, &s->ground_truth));
  LS_RETURN_IF_ERROR(open(nl::kEventOrderFile, nl::kEventOrderHeader, &s->event_order));
  s->images = std::make_unique<native_internal::ImageQueue>(folder, staging.string(), options.png_compression);
  return std::unique_ptr<NativeDatasetStreamWriter>(new NativeDatasetStreamWriter(std::move(s)));
}

// The frame's images: named as WriteNativeDataset names them, queued for
// the workers (in memory) or staged now (by path).
Status NativeDatasetStreamWriter::AddFrame(const RgbdFrame& f, std::string* rgb, std::string* depth) {
  State& s = *state_;
  const fs::path dir(s.output->target()), staging(s.output->staging());
  for (const bool is_depth : {false, true}) {
    const bool in_memory = is_depth ? f.HasDepthBuffer() : f.HasRgbBuffer();
    const std::string& path = is_depth ? f.depth_path : f.rgb_path;
    if (!in_memory && path.empty()) continue;
    std::string& rel = is_depth ? *depth : *rgb;
    rel = native_internal::UniqueImageName(is_depth ? nl::kDepthFolder : nl::kRgbFolder,
                                           is_depth ? f.depth_stamp : f.stamp, &s.image_names);
    if (in_memory) {
      LS_ASSIGN_OR_RETURN(auto image, is_depth ? f.Depth() : f.Rgb());
      LS_RETURN_IF_ERROR(s.images->Add(rel, std::move(image)));
    } else {
      LS_RETURN_IF_ERROR(
          native_internal::StageImage({&f, is_depth, rel}, dir, staging, s.options.png_compression, nullptr));
      std::error_code ec;
      s.sources.insert(fs::weakly_canonical(path, ec).string());
    }
  }
  return Status::Ok();
}

Status NativeDatasetStreamWriter::Add(const SensorEvent& event) {
  State& s = *state_;
  if (s.finished) return InvalidArgument(s.folder + ": event added after Finish");
  LS_RETURN_IF_ERROR(s.error);
  const auto fail = [&](Status e) {
    s.error = e;
    return e;
  };
  const Timestamp stamp = StampOf(event);
  if (s.any && stamp < s.last_stamp) {
    return fail(InvalidArgument(s.folder + ": event at stamp " + std::to_string(stamp) + " ns added after one at " +
                                std::to_string(s.last_stamp) + " ns; events must come in time order"));
  }
  s.any = true;
  s.last_stamp = stamp;
  std::string stream, rgb, depth;
  if (Status e = s.index.Add(event, &stream); !e.ok()) return fail(e);
  if (const auto* scan = std::get_if<LaserScan>(&event); scan != nullptr && s.lasers.count(scan->sensor) == 0) {
    auto file = AppendFile::Create(s.output->staging(), nl::LaserFile(scan->sensor), s.folder);
    if (!file.ok()) return fail(file.status());
    LaserFile& laser = s.lasers[scan->sensor];
    laser.file = std::move(*file);
    laser.header_ranges = scan->ranges_m.size();
    const std::string header = native_internal::LaserHeader(laser.header_ranges);
    laser.header_bytes = header.size();
    if (Status e = laser.file->Append(header); !e.ok()) return fail(e);
  }
  if (const auto* f = std::get_if<RgbdFrame>(&event)) {
    if (Status e = AddFrame(*f, &rgb, &depth); !e.ok()) return fail(e);
  }
  s.row.clear();
  if (Status e = native_internal::AppendRow(event, rgb, depth, &s.row); !e.ok()) return fail(e);
  if (Status e = s.FileOf(event).Append(s.row); !e.ok()) return fail(e);
  if (Status e = s.event_order->Append(stream + "\n"); !e.ok()) return fail(e);
  return Status::Ok();
}

std::function<Status(SensorEvent&&)> NativeDatasetStreamWriter::Sink() {
  return [this](SensorEvent&& event) { return Add(event); };
}

Status NativeDatasetStreamWriter::Finish(const SensorLog& metadata, const ProgressFn& progress) {
  State& s = *state_;
  if (s.finished) return InvalidArgument(s.folder + ": the dataset write was already finished");
  s.finished = true;
  LS_RETURN_IF_ERROR(s.error);
  LS_RETURN_IF_ERROR(native_internal::CheckSensors(metadata));
  ReportProgress(progress, 0.0, "writing images");
  LS_RETURN_IF_ERROR(s.images->Close());

  // The stream files, then dataset.yaml, as WriteNativeDataset writes them.
  ReportProgress(progress, 0.5, "writing streams");
  for (const auto& laser : s.index.lasers()) {
    LaserFile& file = s.lasers.at(laser.sensor);
    const std::size_t ranges = s.index.MaxRanges(laser.sensor);
    if (ranges != file.header_ranges) {
      LS_RETURN_IF_ERROR(file.file->RewriteHeader(file.header_bytes, native_internal::LaserHeader(ranges)));
    }
    LS_RETURN_IF_ERROR(file.file->Commit());
  }
  for (auto* file : {&s.odometry, &s.imu, &s.rgbd, &s.ground_truth}) LS_RETURN_IF_ERROR((*file)->Commit());
  if (s.index.needs_event_order()) LS_RETURN_IF_ERROR(s.event_order->Commit());
  s.event_order.reset();  // not needed: the staged file goes
  NativeDatasetHeader header;
  header.name = metadata.name;
  header.lasers = s.index.lasers();
  header.has_camera = metadata.has_camera;
  header.camera = metadata.camera;
  header.extrinsics = metadata.extrinsics;
  header.params = metadata.params;
  const fs::path staging(s.output->staging());
  LS_RETURN_IF_ERROR(WriteFileAtomic((staging / nl::kYamlFile).string(), NativeDatasetYaml(header)));
  native_internal::RemoveStale(staging, s.output->target(), s.index, s.image_names, s.sources);
  LS_RETURN_IF_ERROR(s.output->Publish());
  ReportProgress(progress, 1.0, "dataset written");
  return Status::Ok();
}

}  // namespace locstudio
