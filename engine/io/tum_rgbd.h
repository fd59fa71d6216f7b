#pragma once
// TUM RGB-D benchmark sequence folders (Sturm et al., IROS 2012; file formats:
// https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats):
//
//   rgb.txt, depth.txt     "timestamp filename"            (required)
//   accelerometer.txt      "timestamp ax ay az"            (optional)
//   groundtruth.txt        "timestamp tx ty tz qx qy qz qw" (optional)
//
// with '#' comment lines. Colour and depth images are paired as the
// benchmark's associate.py does it (see ReadTumRgbdSequence). Images are not
// read here: each frame loads its PNGs on first use.

#include <string>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

struct TumRgbdOptions {
  // Largest |t_rgb - (t_depth + offset)| of an associated pair (associate.py
  // --max_difference, default 0.02 s).
  double max_difference_s = 0.02;
  // Added to the depth stamps before matching (associate.py --offset).
  double offset_s = 0.0;

  static const FieldTable<TumRgbdOptions>& Fields();
  Status Validate() const;
};

// Reads the sequence in `folder`:
//  * rgb/depth association exactly as associate.py: every pair with
//    |t_rgb - (t_depth + offset)| < max_difference is a candidate; candidates
//    are taken greedily by increasing difference (ties by rgb, then depth
//    stamp), each stamp used at most once; the result is sorted by rgb stamp.
//    Each pair becomes an RgbdFrame (stamp = rgb stamp, depth_stamp, paths
//    resolved against the folder, image loader set).
//  * accelerometer samples become Imu events with has_gyro = false.
//  * groundtruth poses become GroundTruthPose events (T_world_base is the
//    pose of the camera's optical centre in the motion-capture frame).
//  * camera intrinsics from the folder name: rgbd_dataset_freiburg1_...,
//    freiburg2_..., freiburg3_... get the published calibration of that
//    camera, anything else the ROS default (525, 525, 319.5, 239.5); depth
//    scale 5000 units per metre.
// A missing rgb.txt or depth.txt is an error naming it; a missing
// accelerometer.txt or groundtruth.txt is not.
Expected<SensorLog> ReadTumRgbdSequence(const std::string& folder, const TumRgbdOptions& options = {});

}  // namespace locstudio
