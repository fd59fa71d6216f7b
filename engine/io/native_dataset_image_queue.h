#pragma once
// INTERNAL to engine/io: the worker threads that encode a dataset's
// in-memory images as PNG (EncodePngFast) and write them into its staging
// folder while the frames are still being produced (the frame writer and
// the stream writer). A bounded queue: Add waits while it is full, so the
// images need not stay in memory. Every file is written atomically
// (WriteFileAtomic).

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio::native_internal {

class ImageQueue {
 public:
  // `folder` is the dataset (for messages), `staging` where the files go.
  ImageQueue(std::string folder, std::string staging, int png_level);
  ~ImageQueue();  // Close()
  ImageQueue(const ImageQueue&) = delete;
  ImageQueue& operator=(const ImageQueue&) = delete;

  // Queues `image` for <staging>/<rel>. Returns the error of an earlier
  // write ("<folder>/<rel>: cannot write the image: ..."); after one,
  // nothing more is written.
  Status Add(std::string rel, std::shared_ptr<const Image> image);
  // The first failed write so far.
  Status Error();
  // Waits for every queued image; the first failed write. Idempotent.
  Status Close();
  bool closed() const { return closed_; }
  // The files written (paths inside the dataset); complete after Close.
  const std::set<std::string>& written() const { return written_; }

 private:
  struct Job {
    std::string rel;
    std::shared_ptr<const Image> image;
  };
  void Work();

  const std::string folder_, staging_;
  const int png_level_;
  bool closed_ = false;  // the producer's thread only

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;  // guarded by mutex_, as are the fields below
  bool closing_ = false;
  Status error_ = Status::Ok();  // the first failed write
  std::set<std::string> written_;
  std::vector<std::thread> workers_;
};

}  // namespace locstudio::native_internal
