#include "engine/io/native_dataset_image_queue.h"

#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/io/native_dataset_png.h"

namespace locstudio::native_internal {

namespace {

namespace fs = std::filesystem;

// Images waiting for a worker: three RGB-D frames, ~1.5 MB each at 640 x 480.
constexpr std::size_t kQueueImages = 12;
// Two workers: while one waits for the disk (each file is flushed before
// its rename), the other encodes.
constexpr int kWorkers = 2;

}  // namespace

ImageQueue::ImageQueue(std::string folder, std::string staging, int png_level)
    : folder_(std::move(folder)), staging_(std::move(staging)), png_level_(png_level) {
  for (int i = 0; i < kWorkers; ++i) workers_.emplace_back([this] { Work(); });
}

ImageQueue::~ImageQueue() { (void)Close(); }

void ImageQueue::Work() {
  std::string png;
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      changed_.notify_all();
      if (!error_.ok()) continue;  // drain: nothing more is written after a failure
    }
    const std::string target = (fs::path(folder_) / job.rel).string();
    Status s = EncodePngFast(*job.image, png_level_, &png);
    if (s.ok()) s = WriteFileAtomic((fs::path(staging_) / job.rel).string(), png);
    job.image.reset();  // the buffer goes now, not with the next job
    std::lock_guard lock(mutex_);
    if (s.ok()) {
      written_.insert(job.rel);
    } else if (error_.ok()) {
      error_ = Status(s.code(), target + ": cannot write the image: " + s.message());
    }
  }
}

Status ImageQueue::Add(std::string rel, std::shared_ptr<const Image> image) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kQueueImages; });
  queue_.push_back({std::move(rel), std::move(image)});
  changed_.notify_all();
  return error_;
}

Status ImageQueue::Error() {
  std::lock_guard lock(mutex_);
  return error_;
}

Status ImageQueue::Close() {
  if (!closed_) {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    for (auto& t : workers_) t.join();
    workers_.clear();
    closed_ = true;
  }
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace locstudio::native_internal
