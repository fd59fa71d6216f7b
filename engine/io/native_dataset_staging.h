#pragma once
// INTERNAL to engine/io: what the native dataset writer
// (native_dataset_writer.cpp), the frame writer that streams a run's images
// into a dataset while it is simulated (native_dataset_frame_writer) and the
// stream writer that appends whole events (native_dataset_stream_writer)
// share: the dataset's PublishedOutput (a staging folder beside the target,
// published with one rename), the staging of one image, the removal of what
// the new version no longer uses, and the write that fills and publishes it.

#include <filesystem>
#include <set>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/published_output.h"
#include "engine/core/status.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_rows.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio::native_internal {

// The images a frame writer already put into the staging folder: their
// paths inside the dataset ("rgb/<stamp>.png"). A log's frame whose image
// path is <folder>/<rel> with `rel` in this set is not encoded or copied
// again; its staged file is committed.
struct Prestaged {
  std::set<std::string> rel;
};

// One image of a frame to stage: its colour or depth, as `rel` inside the
// dataset.
struct ImageJob {
  const RgbdFrame* frame = nullptr;
  bool depth = false;
  std::string rel;
};

// Puts the job's image into `staging` (a copy of the current dataset
// `folder`, so an image that already is that very file of the dataset is
// there). A file of the copy is replaced, never written through: it is a
// hard link to the current dataset's file. Images in memory are encoded at
// `png_level`; images given by path are copied (PNG) or re-encoded.
Status StageImage(const ImageJob& job, const std::filesystem::path& folder, const std::filesystem::path& staging,
                  int png_level, const Prestaged* prestaged);

// Removes from the staging folder `dir` what the current dataset `folder`
// holds that the new one does not use: laser_*.csv of sensors `index` has
// not seen, event_order.csv when it is not needed, PNGs in rgb/ and depth/
// that are neither among `images` (the new rgbd.csv's files) nor among
// `sources` (canonical paths the written frames still load from).
void RemoveStale(const std::filesystem::path& dir, const std::filesystem::path& folder, const StreamIndex& index,
                 const std::set<std::string>& images, const std::set<std::string>& sources);

// WriteNativeDataset with images staged beforehand into `output`'s staging
// folder (`prestaged` and `output` may be null: then it begins its own
// output, a copy of the current dataset). Publishes `output` on success.
Status WriteNativeDatasetStaged(const std::string& folder, const SensorLog& log,
                                const NativeDatasetWriteOptions& options, const ProgressFn& progress,
                                const Prestaged* prestaged, PublishedOutput* output);

}  // namespace locstudio::native_internal
