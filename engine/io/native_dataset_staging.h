#pragma once
// INTERNAL to engine/io: what the native dataset writer
// (native_dataset_writer.cpp) and the frame writer that streams a run's
// images into a dataset while it is simulated (native_dataset_frame_writer)
// share: the dataset's PublishedOutput (a staging folder beside the target,
// published with one rename) and the write that fills and publishes it.

#include <set>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/published_output.h"
#include "engine/core/status.h"
#include "engine/io/native_dataset.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio::native_internal {

// The images a frame writer already put into the staging folder: their
// paths inside the dataset ("rgb/<stamp>.png"). A log's frame whose image
// path is <folder>/<rel> with `rel` in this set is not encoded or copied
// again; its staged file is committed.
struct Prestaged {
  std::set<std::string> rel;
};

// WriteNativeDataset with images staged beforehand into `output`'s staging
// folder (`prestaged` and `output` may be null: then it begins its own
// output, a copy of the current dataset). Publishes `output` on success.
Status WriteNativeDatasetStaged(const std::string& folder, const SensorLog& log,
                                const NativeDatasetWriteOptions& options, const ProgressFn& progress,
                                const Prestaged* prestaged, PublishedOutput* output);

}  // namespace locstudio::native_internal
