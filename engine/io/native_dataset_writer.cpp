// Writer of the native dataset folder (layout: native_dataset_layout.h,
// docs/formats.md). The new version is built in a staging folder beside the
// target that starts as a hard-linked copy of the current one, then
// published with one rename (PublishedOutput): a reader, and a write that
// fails or is killed, sees the previous dataset or the new one, never a mix.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/io/csv_row.h"
#include "engine/io/image_io.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_layout.h"
#include "engine/io/native_dataset_png.h"
#include "engine/io/native_dataset_staging.h"
#include "engine/io/native_dataset_yaml.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
namespace nl = native_layout;

bool SameBits(const Pose2& a, const Pose2& b) {
  return std::bit_cast<std::uint64_t>(a.x()) == std::bit_cast<std::uint64_t>(b.x()) &&
         std::bit_cast<std::uint64_t>(a.y()) == std::bit_cast<std::uint64_t>(b.y()) &&
         std::bit_cast<std::uint64_t>(a.yaw()) == std::bit_cast<std::uint64_t>(b.yaw());
}

Status CheckFinite(const std::vector<double>& values, const std::string& what, Timestamp stamp) {
  for (double v : values) {
    if (!std::isfinite(v)) {
      return InvalidArgument(what + " at stamp " + std::to_string(stamp) + " ns holds a non-finite value (" +
                             FormatShortest(v) + "); the native format stores only finite numbers there");
    }
  }
  return Status::Ok();
}

std::string F(double v) { return FormatShortest(v); }
std::string F(float v) { return FormatShortest(v); }

// One CSV text per stream, in log order.
struct Streams {
  NativeDatasetHeader header;
  std::map<std::string, std::string> laser_csv;  // sensor -> text
  std::map<std::string, std::size_t> laser_rank;
  std::map<std::string, std::size_t> max_ranges;
  std::string odometry, imu, ground_truth, rgbd, event_order;
  bool needs_event_order = false;
};

Status AddScan(const LaserScan& s, Streams* out) {
  if (!IsValidSensorName(s.sensor)) {
    return InvalidArgument("laser sensor name " + QuoteForMessage(s.sensor) +
                           " cannot be part of a file name (expected letters, digits, '_', '-', '.')");
  }
  auto [it, added] = out->laser_rank.emplace(s.sensor, out->header.lasers.size());
  if (added) out->header.lasers.push_back({s.sensor, s.T_base_laser, 0});
  if (!SameBits(out->header.lasers[it->second].T_base_laser, s.T_base_laser)) {
    return InvalidArgument("laser '" + s.sensor + "': scans have different T_base_laser (at stamp " +
                           std::to_string(s.stamp) + " ns); the native format stores one per sensor");
  }
  LS_RETURN_IF_ERROR(CheckFinite({static_cast<double>(s.angle_min_rad), static_cast<double>(s.angle_increment_rad),
                                  static_cast<double>(s.range_min_m), static_cast<double>(s.range_max_m),
                                  s.T_odom_base.x(), s.T_odom_base.y(), s.T_odom_base.yaw()},
                                 "laser scan '" + s.sensor + "'", s.stamp));
  std::string& csv = out->laser_csv[s.sensor];
  csv += std::to_string(s.stamp) + "," + F(s.angle_min_rad) + "," + F(s.angle_increment_rad) + "," + F(s.range_min_m) +
         "," + F(s.range_max_m) + "," + (s.has_odom_pose ? "1," : "0,") + F(s.T_odom_base.x()) + "," +
         F(s.T_odom_base.y()) + "," + F(s.T_odom_base.yaw());
  for (float r : s.ranges_m) csv += "," + F(r);
  csv += "\n";
  std::size_t& m = out->max_ranges[s.sensor];
  m = std::max(m, s.ranges_m.size());
  return Status::Ok();
}

// Unique file names for the frame images: <stamp_ns>.png, <stamp_ns>_1.png...
std::string UniqueName(const char* folder, Timestamp stamp, std::set<std::string>* used) {
  std::string name = std::string(folder) + "/" + std::to_string(stamp) + ".png";
  for (int k = 1; !used->insert(name).second; ++k) {
    name = std::string(folder) + "/" + std::to_string(stamp) + "_" + std::to_string(k) + ".png";
  }
  return name;
}

struct ImageJob {
  const RgbdFrame* frame = nullptr;
  bool depth = false;
  std::string rel;  // path inside the dataset folder
};

bool IsPng(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png";
}

// Puts the job's image into the staging folder (a copy of the current
// dataset, so an image that already is that very file of the dataset is
// there). A file of the copy is replaced, never written through: it is a
// hard link to the current dataset's file.
Status StageImage(const ImageJob& job, const fs::path& folder, const fs::path& staging, int png_level,
                  const native_internal::Prestaged* prestaged) {
  const RgbdFrame& f = *job.frame;
  const fs::path target = staging / job.rel;
  const std::string& path = job.depth ? f.depth_path : f.rgb_path;
  if (prestaged != nullptr && prestaged->rel.count(job.rel) != 0 &&
      fs::absolute(path).lexically_normal() == folder / job.rel) {
    return Status::Ok();  // a frame writer put it there
  }
  if (job.depth ? f.HasDepthBuffer() : f.HasRgbBuffer()) {
    LS_ASSIGN_OR_RETURN(const auto image, job.depth ? f.Depth() : f.Rgb());
    thread_local std::string png;
    const Status encoded = EncodePngFast(*image, png_level, &png);
    if (!encoded.ok()) return Status(encoded.code(), target.string() + ": " + encoded.message());
    return WriteFileAtomic(target.string(), png);
  }
  const std::string& source = job.depth ? f.depth_path : f.rgb_path;
  std::error_code ec;
  if (fs::equivalent(source, folder / job.rel, ec)) return Status::Ok();
  if (!IsPng(source)) {
    LS_ASSIGN_OR_RETURN(const Image image, ReadImage(source));
    return WritePng(target.string(), image);
  }
  if (!fs::is_regular_file(source, ec)) return NotFound(source + ": no such image file (RGB-D frame source)");
  fs::create_directories(target.parent_path(), ec);
  fs::remove(target, ec);
  if (!fs::copy_file(source, target, ec)) {
    return IoError(source + ": cannot copy into the dataset: " + ec.message());
  }
  return Status::Ok();
}

// The log's extrinsics and camera as the native format can store them.
Status CheckSensors(const SensorLog& log) {
  for (const auto& e : log.extrinsics) {
    const auto& t = e.T_base_sensor.translation();
    const auto& q = e.T_base_sensor.rotation();
    LS_RETURN_IF_ERROR(
        CheckFinite({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}, "extrinsics of '" + e.sensor + "'", 0));
  }
  if (log.has_camera) {
    const CameraInfo& c = log.camera;
    LS_RETURN_IF_ERROR(CheckFinite({c.fx, c.fy, c.cx, c.cy, c.depth_scale}, "camera intrinsics", 0));
    LS_RETURN_IF_ERROR(CheckFinite(c.distortion, "camera distortion", 0));
    if (c.width < 1 || c.height < 1 || c.width > (1 << 16) || c.height > (1 << 16) || c.distortion.size() > 14) {
      return InvalidArgument("camera: expected 1..65536 pixels a side and at most 14 distortion coefficients, got " +
                             std::to_string(c.width) + " x " + std::to_string(c.height) + " and " +
                             std::to_string(c.distortion.size()));
    }
  }
  return Status::Ok();
}

Status BuildStreams(const SensorLog& log, Streams* out, std::vector<ImageJob>* images) {
  out->header.name = log.name;
  out->header.has_camera = log.has_camera;
  out->header.camera = log.camera;
  out->header.extrinsics = log.extrinsics;
  out->header.params = log.params;
  std::set<std::string> used_names;
  std::size_t last_rank = 0;
  Timestamp last_stamp = 0;
  bool first = true;
  for (const SensorEvent& event : log) {
    std::string stream;
    if (const auto* s = std::get_if<LaserScan>(&event)) {
      LS_RETURN_IF_ERROR(AddScan(*s, out));
      stream = nl::LaserStream(s->sensor);
    } else if (const auto* o = std::get_if<Odometry>(&event)) {
      LS_RETURN_IF_ERROR(
          CheckFinite({o->T_odom_base.x(), o->T_odom_base.y(), o->T_odom_base.yaw(), o->v_mps, o->omega_rps},
                      "odometry", o->stamp));
      out->odometry += std::to_string(o->stamp) + "," + F(o->T_odom_base.x()) + "," + F(o->T_odom_base.y()) + "," +
                       F(o->T_odom_base.yaw()) + "," + F(o->v_mps) + "," + F(o->omega_rps) + "\n";
      stream = nl::kOdometryStream;
    } else if (const auto* m = std::get_if<Imu>(&event)) {
      const auto& g = m->gyro_rps;
      const auto& a = m->accel_mps2;
      LS_RETURN_IF_ERROR(CheckFinite({g.x(), g.y(), g.z(), a.x(), a.y(), a.z()}, "imu sample", m->stamp));
      out->imu += std::to_string(m->stamp) + "," + F(g.x()) + "," + F(g.y()) + "," + F(g.z()) + "," + F(a.x()) + "," +
                  F(a.y()) + "," + F(a.z()) + (m->has_gyro ? ",1\n" : ",0\n");
      stream = nl::kImuStream;
    } else if (const auto* f = std::get_if<RgbdFrame>(&event)) {
      std::string rgb, depth;
      if (f->HasRgbBuffer() || !f->rgb_path.empty()) {
        rgb = UniqueName(nl::kRgbFolder, f->stamp, &used_names);
        images->push_back({f, false, rgb});
      }
      if (f->HasDepthBuffer() || !f->depth_path.empty()) {
        depth = UniqueName(nl::kDepthFolder, f->depth_stamp, &used_names);
        images->push_back({f, true, depth});
      }
      out->rgbd += std::to_string(f->stamp) + "," + std::to_string(f->depth_stamp) + "," + rgb + "," + depth + "\n";
      stream = nl::kRgbdStream;
    } else if (const auto* gt = std::get_if<GroundTruthPose>(&event)) {
      const auto& t = gt->T_world_base.translation();
      const auto& q = gt->T_world_base.rotation();
      LS_RETURN_IF_ERROR(CheckFinite({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}, "ground truth", gt->stamp));
      out->ground_truth += std::to_string(gt->stamp) + "," + F(t.x()) + "," + F(t.y()) + "," + F(t.z()) + "," +
                           F(q.x()) + "," + F(q.y()) + "," + F(q.z()) + "," + F(q.w()) + "\n";
      stream = nl::kGroundTruthStream;
    }
    out->event_order += stream + "\n";
    // The default merge orders equal stamps by stream rank; record the order
    // explicitly when the log does otherwise.
    const std::size_t rank = std::holds_alternative<LaserScan>(event)
                                 ? out->laser_rank.at(std::get<LaserScan>(event).sensor)
                                 : (1u << 30) + event.index();
    const Timestamp stamp = StampOf(event);
    if (!first && stamp == last_stamp && rank < last_rank) out->needs_event_order = true;
    first = false;
    last_stamp = stamp;
    last_rank = rank;
  }
  return CheckSensors(log);
}

// Removes from the staging folder `dir` what the current dataset `folder`
// holds that the new one does not use. `images` are the new rgbd.csv's
// files; `sources` (canonical paths) the files the written log's frames
// still load from, which stay too.
void RemoveStale(const fs::path& dir, const fs::path& folder, const Streams& streams,
                 const std::set<std::string>& images, const std::set<std::string>& sources) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file(ec) || name.rfind("laser_", 0) != 0 || entry.path().extension() != ".csv") continue;
    const std::string sensor = name.substr(6, name.size() - 6 - 4);
    if (streams.laser_rank.count(sensor) == 0) fs::remove(entry.path(), ec);
  }
  if (!streams.needs_event_order) fs::remove(dir / nl::kEventOrderFile, ec);
  for (const char* sub : {nl::kRgbFolder, nl::kDepthFolder}) {
    for (const auto& entry : fs::directory_iterator(dir / sub, ec)) {
      const std::string rel = std::string(sub) + "/" + entry.path().filename().string();
      if (!entry.is_regular_file(ec) || !IsPng(rel) || images.count(rel) != 0) continue;
      if (sources.count(fs::weakly_canonical(folder / rel, ec).string()) == 0) fs::remove(entry.path(), ec);
    }
  }
}

// The stream files' texts, dataset.yaml last so that it is renamed into
// place last.
std::vector<std::pair<std::string, std::string>> StreamTexts(const Streams& streams) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (const auto& laser : streams.header.lasers) {
    std::string header = nl::kLaserFixedHeader;
    for (std::size_t i = 0; i < streams.max_ranges.at(laser.sensor); ++i) header += ",r" + std::to_string(i);
    texts.emplace_back(nl::LaserFile(laser.sensor), header + "\n" + streams.laser_csv.at(laser.sensor));
  }
  texts.emplace_back(nl::kOdometryFile, std::string(nl::kOdometryHeader) + "\n" + streams.odometry);
  texts.emplace_back(nl::kImuFile, std::string(nl::kImuHeader) + "\n" + streams.imu);
  texts.emplace_back(nl::kRgbdFile, std::string(nl::kRgbdHeader) + "\n" + streams.rgbd);
  texts.emplace_back(nl::kGroundTruthFile, std::string(nl::kGroundTruthHeader) + "\n" + streams.ground_truth);
  if (streams.needs_event_order) {
    texts.emplace_back(nl::kEventOrderFile, std::string(nl::kEventOrderHeader) + "\n" + streams.event_order);
  }
  texts.emplace_back(nl::kYamlFile, NativeDatasetYaml(streams.header));
  return texts;
}

// What staging the images did: every image file of the new rgbd.csv, and
// the canonical paths the log's frames load from.
struct StagedImages {
  std::set<std::string> names;
  std::set<std::string> sources;
};

// Stages the images. They are encoded and written by a few threads (PNG
// encoding and the per-file fsync dominate for simulated runs); the calling
// thread takes part and reports the progress.
Expected<StagedImages> StageImages(const std::vector<ImageJob>& images, const fs::path& dir, const fs::path& staging,
                                   int png_level, const native_internal::Prestaged* prestaged,
                                   const ProgressFn& progress) {
  std::vector<Status> results(images.size());
  std::atomic<std::size_t> next{0}, done{0};
  const auto stage = [&](bool report) {
    for (std::size_t i = next++; i < images.size(); i = next++) {
      results[i] = StageImage(images[i], dir, staging, png_level, prestaged);
      const std::size_t d = ++done;
      if (report) {
        ReportProgress(progress, 0.9 * static_cast<double>(d) / static_cast<double>(images.size()), "writing images");
      }
    }
  };
  {
    // Up to 4 in all, even on 2 cores: the threads also wait for fsync.
    const std::size_t helpers = std::min<std::size_t>(3, images.size() / 8);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < helpers; ++t) threads.emplace_back(stage, false);
    stage(true);
    for (auto& t : threads) t.join();
  }
  StagedImages out;
  std::error_code ec;
  for (std::size_t i = 0; i < images.size(); ++i) {
    LS_RETURN_IF_ERROR(results[i]);
    out.names.insert(images[i].rel);
    const RgbdFrame& f = *images[i].frame;
    const std::string& source = images[i].depth ? f.depth_path : f.rgb_path;
    if (!source.empty()) out.sources.insert(fs::weakly_canonical(source, ec).string());
  }
  return out;
}

}  // namespace

Status WriteNativeDataset(const std::string& folder, const SensorLog& log, const ProgressFn& progress) {
  return WriteNativeDataset(folder, log, NativeDatasetWriteOptions{}, progress);
}

Status WriteNativeDataset(const std::string& folder, const SensorLog& log, const NativeDatasetWriteOptions& options,
                          const ProgressFn& progress) {
  return native_internal::WriteNativeDatasetStaged(folder, log, options, progress, nullptr, nullptr);
}

namespace native_internal {

Status WriteNativeDatasetStaged(const std::string& folder, const SensorLog& log,
                                const NativeDatasetWriteOptions& options, const ProgressFn& progress,
                                const Prestaged* prestaged, PublishedOutput* output) {
  Streams streams;
  std::vector<ImageJob> images;
  LS_RETURN_IF_ERROR(BuildStreams(log, &streams, &images));
  std::unique_ptr<PublishedOutput> own;
  if (output == nullptr) {
    LS_ASSIGN_OR_RETURN(own, PublishedOutput::Begin(folder, PublishedOutput::Start::kCopyOfCurrent));
    output = own.get();
  }
  const fs::path dir(output->target());
  const fs::path staging(output->staging());

  // Stage everything; nothing in the dataset changes until all of it worked.
  const std::vector<std::pair<std::string, std::string>> texts = StreamTexts(streams);
  LS_ASSIGN_OR_RETURN(StagedImages staged,
                      StageImages(images, dir, staging, options.png_compression, prestaged, progress));
  ReportProgress(progress, 0.9, "writing streams");
  for (const auto& [rel, text] : texts) LS_RETURN_IF_ERROR(WriteFileAtomic((staging / rel).string(), text));
  RemoveStale(staging, dir, streams, staged.names, staged.sources);
  LS_RETURN_IF_ERROR(output->Publish());
  ReportProgress(progress, 1.0, "dataset written");
  return Status::Ok();
}

}  // namespace native_internal

}  // namespace locstudio
