#pragma once
// INTERNAL to engine/io: what the native dataset writer
// (native_dataset_writer.cpp) and the frame writer that streams a run's
// images into a dataset while it is simulated (native_dataset_frame_writer)
// share: the private staging folder inside the target and the commit that
// moves everything into place.

#include <set>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/io/native_dataset.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio::native_internal {

// <folder>/.locstudio-staging-<pid>
std::string StagingFolder(const std::string& folder);

// The images a frame writer already put into the staging folder: their
// paths inside the dataset ("rgb/<stamp>.png"). A log's frame whose image
// path is <folder>/<rel> with `rel` in this set is not encoded or copied
// again; its staged file is committed.
struct Prestaged {
  std::set<std::string> rel;
};

// WriteNativeDataset with images staged beforehand (`prestaged` may be
// null). Removes the staging folder however it ends.
Status WriteNativeDatasetStaged(const std::string& folder, const SensorLog& log,
                                const NativeDatasetWriteOptions& options, const ProgressFn& progress,
                                const Prestaged* prestaged);

}  // namespace locstudio::native_internal
