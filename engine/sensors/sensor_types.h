#pragma once
// The measurements a SensorLog holds. Frames follow engine/core/pose.h:
// T_base_laser maps laser-frame points into the robot base frame.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/sensors/image.h"

namespace locstudio {

// A planar range scan. Beam i points at angle_min_rad + i * angle_increment_rad
// in the laser frame. A reading >= range_max_m means "no return".
struct LaserScan {
  Timestamp stamp = 0;
  std::string sensor = "laser";  // "front", "rear", ...
  float angle_min_rad = 0.0f;
  float angle_increment_rad = 0.0f;
  float range_min_m = 0.0f;
  float range_max_m = 0.0f;
  std::vector<float> ranges_m;
  Pose2 T_base_laser;
  // Pose of the base in the odometry frame at the scan, where the log gives
  // it (CARMEN FLASER / ROBOTLASER1 carry one).
  bool has_odom_pose = false;
  Pose2 T_odom_base;

  float AngleOf(std::size_t beam) const { return angle_min_rad + static_cast<float>(beam) * angle_increment_rad; }
};

// Wheel odometry: the pose of the base in the odometry frame, with optional
// velocities.
struct Odometry {
  Timestamp stamp = 0;
  Pose2 T_odom_base;
  double v_mps = 0.0;      // forward velocity
  double omega_rps = 0.0;  // yaw rate
};

// Angular rate and specific force in the IMU frame.
struct Imu {
  Timestamp stamp = 0;
  Eigen::Vector3d gyro_rps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  bool has_gyro = true;  // TUM sequences carry only an accelerometer
};

struct CameraInfo {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
  // Radial-tangential k1 k2 p1 p2 k3.
  std::vector<double> distortion;
  double depth_scale = 5000.0;  // raw depth units per metre (TUM: 5000)
};

// Loads an image from a path on first use (set by the importer that knows the
// file format, so sensors need no image codec).
using ImageLoader = std::function<Expected<Image>(const std::string& path)>;

// One colour + depth pair. Buffers are either given or loaded lazily from
// their paths through `loader`.
class RgbdFrame {
 public:
  Timestamp stamp = 0;        // colour stamp
  Timestamp depth_stamp = 0;  // stamp of the associated depth image
  std::string rgb_path;
  std::string depth_path;

  void SetLoader(ImageLoader loader) { loader_ = std::move(loader); }
  void SetRgb(Image image) { rgb_ = std::make_shared<const Image>(std::move(image)); }
  void SetDepth(Image image) { depth_ = std::make_shared<const Image>(std::move(image)); }

  // Loads (once) and returns the image; an error names the path.
  Expected<std::shared_ptr<const Image>> Rgb() const;
  Expected<std::shared_ptr<const Image>> Depth() const;
  bool HasRgbBuffer() const { return rgb_ != nullptr; }
  bool HasDepthBuffer() const { return depth_ != nullptr; }

 private:
  Expected<std::shared_ptr<const Image>> Load(const std::string& path, std::shared_ptr<const Image>& slot) const;
  ImageLoader loader_;
  mutable std::shared_ptr<const Image> rgb_;
  mutable std::shared_ptr<const Image> depth_;
};

// A reference pose of the robot (motion capture, SLAM-corrected log pose,
// simulator truth).
struct GroundTruthPose {
  Timestamp stamp = 0;
  Pose3 T_world_base;
};

// A pre-surveyed ground-truth point (the VACF paper's "X" marks): where the
// robot truly was at a given time. Heading is optional.
struct GroundTruthPoint {
  std::string name;
  Timestamp stamp = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  bool has_yaw = true;
};

// Fixed transform of a named sensor on the robot.
struct Extrinsics {
  std::string sensor;
  Pose3 T_base_sensor;
};

}  // namespace locstudio
