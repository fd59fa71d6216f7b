#pragma once
// locstudio's own dataset folder: dataset.yaml plus one plain CSV file per
// stream, and the RGB-D images as PNG files. The exact layout is in
// docs/formats.md:
//
//   dataset.yaml          format, schema_version, name, sensors (lasers with
//                         T_base_laser, camera intrinsics, extrinsics), params
//   laser_<sensor>.csv    stamp_ns,angle_min,angle_increment,range_min,range_max,
//                         has_odom,odom_x,odom_y,odom_yaw,r0,r1,...
//   odometry.csv          stamp_ns,x,y,yaw,v,omega
//   imu.csv               stamp_ns,gx,gy,gz,ax,ay,az,has_gyro
//   ground_truth.csv      stamp_ns,x,y,z,qx,qy,qz,qw
//   rgbd.csv              stamp_ns,depth_stamp_ns,rgb_file,depth_file
//   rgb/, depth/          PNG images (8-bit RGB or grey; 16-bit depth)
//   event_order.csv       only when events of different streams share a stamp
//                         in an order the default merge would not restore
//
// The round trip is lossless: stamps are int64 nanoseconds and every float
// and double is written in its shortest round-trip form (std::to_chars), so
// ReadNativeDataset(WriteNativeDataset(log)) holds the same values bit for
// bit. (Pose3 re-normalizes its quaternion on construction, which can move a
// unit quaternion by one ulp; the file itself holds the exact bits.)

#include <limits>
#include <memory>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sensors/sensor_stream.h"

namespace locstudio {

struct NativeDatasetStreamOptions {
  // Lines per file beyond which reading fails (the stream holds one row at
  // a time, so by default there is no limit).
  long max_lines = std::numeric_limits<long>::max();
  // The kinds of event to read, a bit (1 << SensorKind) each; the files of
  // the others are not opened (e.g. only ground_truth.csv for evaluation).
  unsigned kinds = ~0u;
};

// The folder's events in log order, read a row at a time from each file and
// merged as they go, so memory does not grow with the log. Each file must
// hold its stream in time order (the writer's order); errors name FILE:LINE
// as ReadNativeDataset's do, when the stream reaches them.
Expected<std::unique_ptr<SensorStream>> OpenNativeDatasetStream(const std::string& folder,
                                                                const NativeDatasetStreamOptions& options = {});

// Reads the folder whole (the stream above, drained). RGB-D frames load their images lazily from rgb/ and
// depth/. Malformed files give "FILE:LINE: expected ..., got ..." errors.
Expected<SensorLog> ReadNativeDataset(const std::string& folder, const ProgressFn& progress = {});

// Writes `log` into `folder` (created if needed). Every file is written
// atomically; all of them are first staged inside the folder, so a failure
// (e.g. a missing source image) leaves an existing dataset untouched. Writing
// over an existing dataset replaces the files the format owns and removes
// the ones the new log no longer uses (other laser_*.csv, unreferenced PNGs in
// rgb/ and depth/). Images held only in memory are encoded as PNG; images
// given by path are copied (PNG) or re-encoded (other formats).
// Fails with InvalidArgument for what the format cannot hold: a laser sensor
// name that is not a file-name part, scans of one sensor with different
// T_base_laser, non-finite values outside the laser ranges.
// The log is held in memory whole; NativeDatasetStreamWriter
// (native_dataset_stream_writer.h) writes the same folder from events
// handed over one at a time (the simulator's), holding none of them.
Status WriteNativeDataset(const std::string& folder, const SensorLog& log, const ProgressFn& progress = {});

struct NativeDatasetWriteOptions {
  // zlib level (0..9) of the PNGs encoded from images held in memory
  // (simulated frames). 0 stores them uncompressed: the fastest, 1.5 MB per
  // 640 x 480 RGB-D frame; 1 (a literal-only Huffman coder) saves ~40 % on
  // noisy frames at ~4x the CPU; 2..9 are zlib with Z_RLE.
  int png_compression = 0;
};
Status WriteNativeDataset(const std::string& folder, const SensorLog& log, const NativeDatasetWriteOptions& options,
                          const ProgressFn& progress = {});

}  // namespace locstudio
