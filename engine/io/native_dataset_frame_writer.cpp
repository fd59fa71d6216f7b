#include "engine/io/native_dataset_frame_writer.h"

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "engine/core/file_util.h"
#include "engine/io/image_io.h"
#include "engine/io/native_dataset_layout.h"
#include "engine/io/native_dataset_png.h"
#include "engine/io/native_dataset_staging.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
namespace nl = native_layout;

// Frames waiting for a worker; each holds ~1.5 MB at 640 x 480.
constexpr std::size_t kQueueFrames = 6;
// Two workers: while one waits for the disk (each file is flushed before
// its rename), the other encodes.
constexpr int kWorkers = 2;

struct ImageWrite {
  std::string rel;  // inside the dataset
  std::shared_ptr<const Image> image;
};

// The writer's names, as the dataset writer gives them: <stamp_ns>.png,
// <stamp_ns>_1.png, ... in log order.
std::string UniqueName(const char* folder, Timestamp stamp, std::set<std::string>* used) {
  std::string name = std::string(folder) + "/" + std::to_string(stamp) + ".png";
  for (int k = 1; !used->insert(name).second; ++k) {
    name = std::string(folder) + "/" + std::to_string(stamp) + "_" + std::to_string(k) + ".png";
  }
  return name;
}

}  // namespace

struct NativeDatasetFrameWriter::State {
  std::string folder;
  std::string staging;
  std::unique_ptr<PublishedOutput> output;  // removes the staging folder unless published
  NativeDatasetWriteOptions options;
  std::set<std::string> used_names;  // Add's thread only
  bool finished = false;

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<ImageWrite> queue;  // guarded by mutex, as are the fields below
  bool closing = false;
  Status error = Status::Ok();  // the first failed write
  native_internal::Prestaged written;
  std::vector<std::thread> workers;

  void Work() {
    std::string png;
    for (;;) {
      ImageWrite job;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
        changed.notify_all();
        if (!error.ok()) continue;  // drain: nothing more is written after a failure
      }
      const std::string target = (fs::path(folder) / job.rel).string();
      Status s = EncodePngFast(*job.image, options.png_compression, &png);
      if (s.ok()) s = WriteFileAtomic((fs::path(staging) / job.rel).string(), png);
      job.image.reset();  // the buffer goes now, not with the next job
      std::lock_guard lock(mutex);
      if (s.ok()) {
        written.rel.insert(job.rel);
      } else if (error.ok()) {
        error = Status(s.code(), target + ": cannot write the image: " + s.message());
      }
    }
  }
};

NativeDatasetFrameWriter::NativeDatasetFrameWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}

NativeDatasetFrameWriter::~NativeDatasetFrameWriter() { StopWorkers(); }

Expected<std::unique_ptr<NativeDatasetFrameWriter>> NativeDatasetFrameWriter::Open(
    const std::string& folder, const NativeDatasetWriteOptions& options) {
  std::error_code ec;
  auto state = std::make_unique<State>();
  state->folder = folder;
  LS_ASSIGN_OR_RETURN(state->output, PublishedOutput::Begin(folder, PublishedOutput::Start::kCopyOfCurrent));
  state->staging = state->output->staging();
  state->options = options;
  for (const char* sub : {nl::kRgbFolder, nl::kDepthFolder}) {
    fs::create_directories(fs::path(state->staging) / sub, ec);
    if (ec) return IoError(folder + ": cannot create the dataset folder: " + ec.message());
  }
  std::unique_ptr<NativeDatasetFrameWriter> writer(new NativeDatasetFrameWriter(std::move(state)));
  for (int i = 0; i < kWorkers; ++i) writer->state_->workers.emplace_back([s = writer->state_.get()] { s->Work(); });
  return writer;
}

void NativeDatasetFrameWriter::StopWorkers() {
  {
    std::lock_guard lock(state_->mutex);
    state_->closing = true;
  }
  state_->changed.notify_all();
  for (auto& t : state_->workers) t.join();
  state_->workers.clear();
}

Status NativeDatasetFrameWriter::Add(RgbdFrame* frame) {
  State& s = *state_;
  if (s.closing) return InvalidArgument(s.folder + ": frame added after Finish");
  // The names the dataset writer gives the frame's images (it names an image
  // it has in memory or by path).
  std::string rgb, depth;
  if (frame->HasRgbBuffer() || !frame->rgb_path.empty()) rgb = UniqueName(nl::kRgbFolder, frame->stamp, &s.used_names);
  if (frame->HasDepthBuffer() || !frame->depth_path.empty()) {
    depth = UniqueName(nl::kDepthFolder, frame->depth_stamp, &s.used_names);
  }
  const bool rgb_in_memory = rgb.empty() || frame->HasRgbBuffer();
  const bool depth_in_memory = depth.empty() || frame->HasDepthBuffer();
  if (!rgb_in_memory || !depth_in_memory || (rgb.empty() && depth.empty())) {
    std::lock_guard lock(s.mutex);
    return s.error;
  }
  RgbdFrame replaced;
  replaced.stamp = frame->stamp;
  replaced.depth_stamp = frame->depth_stamp;
  replaced.SetLoader(MakeFileImageLoader());
  std::vector<ImageWrite> jobs;
  if (!rgb.empty()) {
    LS_ASSIGN_OR_RETURN(auto image, frame->Rgb());
    jobs.push_back({rgb, std::move(image)});
    replaced.rgb_path = (fs::path(s.folder) / rgb).string();
  }
  if (!depth.empty()) {
    LS_ASSIGN_OR_RETURN(auto image, frame->Depth());
    jobs.push_back({depth, std::move(image)});
    replaced.depth_path = (fs::path(s.folder) / depth).string();
  }
  *frame = std::move(replaced);
  std::unique_lock lock(s.mutex);
  for (auto& job : jobs) {
    s.changed.wait(lock, [&] { return s.queue.size() < 2 * kQueueFrames; });
    s.queue.push_back(std::move(job));
    s.changed.notify_all();
  }
  return s.error;
}

std::function<Status(RgbdFrame*)> NativeDatasetFrameWriter::Sink() {
  return [this](RgbdFrame* frame) { return Add(frame); };
}

Status NativeDatasetFrameWriter::Finish(const SensorLog& log, const ProgressFn& progress) {
  State& s = *state_;
  if (s.finished || s.closing) return InvalidArgument(s.folder + ": the dataset write was already finished");
  ReportProgress(progress, 0.0, "writing images");
  StopWorkers();
  LS_RETURN_IF_ERROR(s.error);
  s.finished = true;
  return native_internal::WriteNativeDatasetStaged(s.folder, log, s.options, progress, &s.written, s.output.get());
}

}  // namespace locstudio
