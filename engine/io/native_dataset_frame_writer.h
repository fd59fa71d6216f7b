#pragma once
// Streams the RGB-D images of a log into a native dataset folder while the
// log is being produced (the simulator's CameraFrameSink), then writes the
// rest of the dataset. The result is the folder WriteNativeDataset writes
// for the same log, byte for byte, with the same atomicity: every image is
// written atomically into the private staging folder inside the target, and
// nothing in the dataset changes before Finish commits (an unfinished or
// failed write leaves an existing dataset as it was).
//
// Add() hands a frame's images to worker threads (a bounded queue: Add
// waits while it is full) that encode them (EncodePngFast, at
// options.png_compression) and write them, so encoding and disk writes
// overlap with whatever produces the frames, and the frames need not stay
// in memory. A failed image write is reported, naming the file, by the next
// Add and by Finish.
//
// For a caller that keeps the log (Simulate with a CameraFrameSink);
// `locstudio-batch simulate` keeps nothing and uses
// NativeDatasetStreamWriter (native_dataset_stream_writer.h) instead.
//
//   auto writer = NativeDatasetFrameWriter::Open(out);
//   auto sim = Simulate(scenario, nullptr, {}, nullptr, nullptr, (*writer)->Sink());
//   (*writer)->Finish(sim->log);

#include <functional>
#include <memory>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/io/native_dataset.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

class NativeDatasetFrameWriter {
 public:
  // Starts a write into `folder` (created if needed).
  static Expected<std::unique_ptr<NativeDatasetFrameWriter>> Open(const std::string& folder,
                                                                  const NativeDatasetWriteOptions& options = {});
  ~NativeDatasetFrameWriter();  // without a successful Finish: drops the staged images
  NativeDatasetFrameWriter(const NativeDatasetFrameWriter&) = delete;
  NativeDatasetFrameWriter& operator=(const NativeDatasetFrameWriter&) = delete;

  // Frames must be added in the order of the log that Finish writes. The
  // images a frame holds in memory are queued for writing and `*frame` is
  // replaced by a frame that loads them (image_io's MakeFileImageLoader)
  // from the dataset's <folder>/rgb/... and depth/... files, which exist once
  // Finish has committed. A frame that refers to image files is left as it
  // is (Finish copies them). Returns the error of an earlier image write.
  Status Add(RgbdFrame* frame);

  // Add as a function (the simulator's CameraFrameSink); valid while the
  // writer lives.
  std::function<Status(RgbdFrame*)> Sink();

  // Waits for the queued images, then writes `log` as WriteNativeDataset
  // does, committing the images already written. Call once.
  Status Finish(const SensorLog& log, const ProgressFn& progress = {});

 private:
  struct State;
  explicit NativeDatasetFrameWriter(std::unique_ptr<State> state);
  void StopWorkers();
  std::unique_ptr<State> state_;
};

}  // namespace locstudio
