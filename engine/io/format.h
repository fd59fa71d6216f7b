#pragma once
// Recognizing the files locstudio reads, by their content (and, where the
// content is ambiguous, their name), and loading any of them through one
// entry point per kind of data.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sensors/sensor_stream.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

enum class FileFormat {
  kUnknown,
  kCarmenLog,      // *.log, *.clf, optionally gzip
  kTumRgbdFolder,  // folder with rgb.txt + depth.txt
  kNativeDataset,  // folder with dataset.yaml
  kTumTrajectory,  // 8 columns: t tx ty tz qx qy qz qw
  kKittiPoses,     // 12 columns: 3x4 row-major
  kMapServerYaml,  // map_server YAML (image: ..., resolution: ...)
  kMapImage,       // bare PGM/PNG occupancy image
  kGtPointsCsv,    // name,stamp_s,x_m,y_m,yaw_deg
  kLsmap,          // *.lsmap hybrid map (maps/lsmap_file.h)
};

const char* FileFormatName(FileFormat format);  // "carmen", "tum", ...
// Parses a user-given name ("carmen", "tum", "kitti", "native", "tum-rgbd",
// "map", "gt-points", "lsmap"); kUnknown if none matches.
FileFormat FileFormatFromName(const std::string& name);
std::vector<std::string> FileFormatNames();

// Looks at the first lines of the file (decompressing gzip) or the folder's
// contents. Never fails: unreadable or unrecognized input is kUnknown.
FileFormat DetectFileFormat(const std::string& path);
// The name ends in .lsmap (any case): a hybrid map, whether or not it exists.
bool IsLsmapPath(const std::string& path);
// Why DetectFileFormat could not look inside `path`: NotFound when it does
// not exist, Unreadable when it is not a folder or a regular file that can be
// opened (a FIFO, a device, no permission). OK when it could read it, so an
// unknown format means the content is not one we know.
Status CheckDetectable(const std::string& path);

// Reads any log-like input (CARMEN, TUM RGB-D folder, native dataset).
Expected<SensorLog> LoadSensorLog(const std::string& path, FileFormat format = FileFormat::kUnknown);

// Any log-like input as a source of streams: a native dataset is streamed
// from its files on every Open (memory does not grow with the log); CARMEN
// logs and TUM RGB-D folders, whose readers need the whole file before the
// first event (CARMEN's mount, ground-truth and timestamp decisions), are
// read once here and held. Errors of a streamed dataset's rows come from the
// streams.
Expected<std::shared_ptr<const LogSource>> OpenLogSource(const std::string& path,
                                                         FileFormat format = FileFormat::kUnknown);

// The ground-truth poses of a source, read in one pass.
Expected<Trajectory> GroundTruthTrajectory(const LogSource& source);

// Reads a trajectory from a trajectory file (TUM, KITTI) or the ground truth
// of a log (CARMEN corrected poses, TUM RGB-D groundtruth.txt, native
// ground_truth.csv). `format` kUnknown means detect.
Expected<Trajectory> LoadTrajectory(const std::string& path, FileFormat format = FileFormat::kUnknown);

// The ground-truth poses of a log as a trajectory.
Trajectory GroundTruthTrajectory(const SensorLog& log);

}  // namespace locstudio
