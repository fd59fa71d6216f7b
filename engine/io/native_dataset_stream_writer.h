#pragma once
// Writes a native dataset folder (native_dataset.h) from events handed over
// one at a time in log order, as the simulator produces them
// (SimulateToSink): each event's row is appended to its stream's CSV file
// at once, so memory stays flat however long the log. The result is the
// folder WriteNativeDataset writes for the log of the same events and
// metadata, byte for byte, with the same atomicity: everything goes into
// the private staging folder beside the target (PublishedOutput), and
// nothing in the dataset changes before Finish publishes it with one
// rename (an unfinished or failed write leaves an existing dataset as it
// was; the destructor drops the staging folder).
//
// What a stream file needs from the whole log is settled at Finish: a laser
// file's header names as many range columns as its longest scan (written
// for the first scan's count and rewritten once if a later scan has more),
// event_order.csv (written as the events come) is kept only when the
// default merge would not restore the order, and dataset.yaml (the
// metadata) is written last.
//
// RGB-D images held in memory are encoded (EncodePngFast, at
// options.png_compression) and written by worker threads behind a bounded
// queue, so the frames need not stay in memory; images given by path are
// copied when their frame is added. A failed image write is reported,
// naming the file, by a later Add and by Finish.
//
//   auto writer = NativeDatasetStreamWriter::Open(out);
//   auto sim = SimulateToSink(scenario, (*writer)->Sink());
//   (*writer)->Finish(sim->log);  // the log's metadata

#include <functional>
#include <memory>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/io/native_dataset.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

class NativeDatasetStreamWriter {
 public:
  // Starts a write into `folder` (created if needed).
  static Expected<std::unique_ptr<NativeDatasetStreamWriter>> Open(const std::string& folder,
                                                                   const NativeDatasetWriteOptions& options = {});
  ~NativeDatasetStreamWriter();  // without a successful Finish: drops the staging folder
  NativeDatasetStreamWriter(const NativeDatasetStreamWriter&) = delete;
  NativeDatasetStreamWriter& operator=(const NativeDatasetStreamWriter&) = delete;

  // The next event of the log; stamps must not decrease. Fails with
  // InvalidArgument for what the format cannot hold (as WriteNativeDataset
  // does) or an event older than the one before, with IoError for a failed
  // write (also of an earlier image). After an error the write cannot be
  // finished.
  Status Add(const SensorEvent& event);

  // Add as the simulator's SensorEventSink; valid while the writer lives.
  std::function<Status(SensorEvent&&)> Sink();

  // Completes the files, writes dataset.yaml from `metadata`'s name,
  // params, extrinsics and camera (its events, if any, are not written:
  // the events are the ones added) and publishes the dataset. Call once.
  Status Finish(const SensorLog& metadata, const ProgressFn& progress = {});

 private:
  struct State;
  explicit NativeDatasetStreamWriter(std::unique_ptr<State> state);
  Status AddFrame(const RgbdFrame& frame, std::string* rgb, std::string* depth);
  std::unique_ptr<State> state_;
};

}  // namespace locstudio
