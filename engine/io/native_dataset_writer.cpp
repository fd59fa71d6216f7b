// Writer of the native dataset folder (layout: native_dataset_layout.h,
// docs/formats.md). The new version is built in a staging folder beside the
// target that starts as a hard-linked copy of the current one, then
// published with one rename (PublishedOutput): a reader, and a write that
// fails or is killed, sees the previous dataset or the new one, never a mix.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "engine/core/file_util.h"
#include "engine/core/published_output.h"
#include "engine/io/image_io.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_layout.h"
#include "engine/io/native_dataset_png.h"
#include "engine/io/native_dataset_rows.h"
#include "engine/io/native_dataset_staging.h"
#include "engine/io/native_dataset_yaml.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
namespace nl = native_layout;

// One CSV text per stream, in log order.
struct Streams {
  NativeDatasetHeader header;
  native_internal::StreamIndex index;
  std::map<std::string, std::string> laser_csv;  // sensor -> text
  std::string odometry, imu, ground_truth, rgbd, event_order;

  std::string& CsvOf(const SensorEvent& event) {
    if (const auto* s = std::get_if<LaserScan>(&event)) return laser_csv[s->sensor];
    if (std::holds_alternative<Odometry>(event)) return odometry;
    if (std::holds_alternative<Imu>(event)) return imu;
    if (std::holds_alternative<RgbdFrame>(event)) return rgbd;
    return ground_truth;
  }
};

bool IsPng(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png";
}

Status BuildStreams(const SensorLog& log, Streams* out, std::vector<native_internal::ImageJob>* images) {
  out->header.name = log.name;
  out->header.has_camera = log.has_camera;
  out->header.camera = log.camera;
  out->header.extrinsics = log.extrinsics;
  out->header.params = log.params;
  std::set<std::string> used_names;
  for (const SensorEvent& event : log) {
    std::string stream, rgb, depth;
    LS_RETURN_IF_ERROR(out->index.Add(event, &stream));
    if (const auto* f = std::get_if<RgbdFrame>(&event)) {
      if (f->HasRgbBuffer() || !f->rgb_path.empty()) {
        rgb = native_internal::UniqueImageName(nl::kRgbFolder, f->stamp, &used_names);
        images->push_back({f, false, rgb});
      }
      if (f->HasDepthBuffer() || !f->depth_path.empty()) {
        depth = native_internal::UniqueImageName(nl::kDepthFolder, f->depth_stamp, &used_names);
        images->push_back({f, true, depth});
      }
    }
    LS_RETURN_IF_ERROR(native_internal::AppendRow(event, rgb, depth, &out->CsvOf(event)));
    out->event_order += stream + "\n";
  }
  out->header.lasers = out->index.lasers();
  return native_internal::CheckSensors(log);
}

// The stream files' texts, dataset.yaml last so that it is renamed into
// place last.
std::vector<std::pair<std::string, std::string>> StreamTexts(const Streams& streams) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (const auto& laser : streams.header.lasers) {
    texts.emplace_back(
        nl::LaserFile(laser.sensor),
        native_internal::LaserHeader(streams.index.MaxRanges(laser.sensor)) + streams.laser_csv.at(laser.sensor));
  }
  texts.emplace_back(nl::kOdometryFile, std::string(nl::kOdometryHeader) + "\n" + streams.odometry);
  texts.emplace_back(nl::kImuFile, std::string(nl::kImuHeader) + "\n" + streams.imu);
  texts.emplace_back(nl::kRgbdFile, std::string(nl::kRgbdHeader) + "\n" + streams.rgbd);
  texts.emplace_back(nl::kGroundTruthFile, std::string(nl::kGroundTruthHeader) + "\n" + streams.ground_truth);
  if (streams.index.needs_event_order()) {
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
Expected<StagedImages> StageImages(const std::vector<native_internal::ImageJob>& images, const fs::path& dir,
                                   const fs::path& staging, int png_level, const native_internal::Prestaged* prestaged,
                                   const ProgressFn& progress) {
  std::vector<Status> results(images.size());
  std::atomic<std::size_t> next{0}, done{0};
  const auto stage = [&](bool report) {
    for (std::size_t i = next++; i < images.size(); i = next++) {
      results[i] = native_internal::StageImage(images[i], dir, staging, png_level, prestaged);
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

Status StageImage(const ImageJob& job, const fs::path& folder, const fs::path& staging, int png_level,
                  const Prestaged* prestaged) {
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

void RemoveStale(const fs::path& dir, const fs::path& folder, const StreamIndex& index,
                 const std::set<std::string>& images, const std::set<std::string>& sources) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file(ec) || name.rfind("laser_", 0) != 0 || entry.path().extension() != ".csv") continue;
    const std::string sensor = name.substr(6, name.size() - 6 - 4);
    if (!index.HasLaser(sensor)) fs::remove(entry.path(), ec);
  }
  if (!index.needs_event_order()) fs::remove(dir / nl::kEventOrderFile, ec);
  for (const char* sub : {nl::kRgbFolder, nl::kDepthFolder}) {
    for (const auto& entry : fs::directory_iterator(dir / sub, ec)) {
      const std::string rel = std::string(sub) + "/" + entry.path().filename().string();
      if (!entry.is_regular_file(ec) || !IsPng(rel) || images.count(rel) != 0) continue;
      if (sources.count(fs::weakly_canonical(folder / rel, ec).string()) == 0) fs::remove(entry.path(), ec);
    }
  }
}

Status WriteNativeDatasetStaged(const std::string& folder, const SensorLog& log,
                                const NativeDatasetWriteOptions& options, const ProgressFn& progress,
                                const Prestaged* prestaged, PublishedOutput* output) {
  Streams streams;
  std::vector<native_internal::ImageJob> images;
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
  RemoveStale(staging, dir, streams.index, staged.names, staged.sources);
  LS_RETURN_IF_ERROR(output->Publish());
  ReportProgress(progress, 1.0, "dataset written");
  return Status::Ok();
}

}  // namespace native_internal

}  // namespace locstudio
