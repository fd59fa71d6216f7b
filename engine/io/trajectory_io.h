#pragma once
// Trajectory files.
//
// TUM RGB-D benchmark format (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats):
//   one pose per line, "timestamp tx ty tz qx qy qz qw" (seconds, metres,
//   Hamilton quaternion with w last), '#' starts a comment line, blank lines
//   are skipped. As in the benchmark's own scripts, commas and tabs also
//   separate values.
//
// KITTI odometry format (devkit readme): one pose per line, the 12 numbers of
//   the row-major 3x4 matrix [R|t] (T_world_camera); stamps come from a
//   separate times file (one stamp in seconds per line) or are index * 0.1 s.

#include <string>

#include "engine/core/status.h"
#include "engine/core/trajectory.h"

namespace locstudio {

// Stamps are parsed exactly (ParseSeconds). Non-unit quaternions are
// normalized; a zero quaternion is an error. Unsorted input is sorted
// (stable, so equal stamps keep their file order). An error names
// file:line and what was expected; a file without any pose is an error.
// The trajectory's name is the file name without folder and extension.
Expected<Trajectory> ReadTumTrajectory(const std::string& path);

// Writes atomically. Stamps carry up to 9 decimals (trailing zeros dropped)
// and numbers the shortest text that reads back to the same double, so
// ReadTumTrajectory gives back the same stamps and translations (and the
// quaternion to the last bit of its normalization).
Status WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);

// Reads a KITTI poses file; `times_path` (optional) must hold exactly one
// stamp per pose. The 3x3 block must be a rotation up to print rounding
// (|R^T R - I| < 1e-3, det > 0); it is re-orthonormalized.
Expected<Trajectory> ReadKittiPoses(const std::string& path, const std::string& times_path = "");

// Writes the poses (and, when `times_path` is given, the stamps) atomically,
// each file on its own.
Status WriteKittiPoses(const std::string& path, const Trajectory& trajectory, const std::string& times_path = "");

}  // namespace locstudio
