#pragma once
// File names and CSV columns of the native dataset folder, shared by its
// reader (native_dataset.cpp) and writer (native_dataset_writer.cpp). The
// layout is documented in docs/formats.md; change both together.

#include <string>
#include <vector>

namespace locstudio::native_layout {

inline constexpr const char* kYamlFile = "dataset.yaml";
inline constexpr const char* kOdometryFile = "odometry.csv";
inline constexpr const char* kImuFile = "imu.csv";
inline constexpr const char* kGroundTruthFile = "ground_truth.csv";
inline constexpr const char* kRgbdFile = "rgbd.csv";
inline constexpr const char* kEventOrderFile = "event_order.csv";
inline constexpr const char* kRgbFolder = "rgb";
inline constexpr const char* kDepthFolder = "depth";

inline constexpr const char* kOdometryHeader = "stamp_ns,x,y,yaw,v,omega";
inline constexpr const char* kImuHeader = "stamp_ns,gx,gy,gz,ax,ay,az,has_gyro";
inline constexpr const char* kGroundTruthHeader = "stamp_ns,x,y,z,qx,qy,qz,qw";
inline constexpr const char* kRgbdHeader = "stamp_ns,depth_stamp_ns,rgb_file,depth_file";
inline constexpr const char* kEventOrderHeader = "stream";
// The fixed columns of laser_<sensor>.csv; the ranges follow as r0, r1, ...
inline constexpr const char* kLaserFixedHeader =
    "stamp_ns,angle_min,angle_increment,range_min,range_max,has_odom,odom_x,odom_y,odom_yaw";
inline constexpr std::size_t kLaserFixedColumns = 9;

// Stream names as event_order.csv lists them; lasers are "laser_<sensor>".
// A stream name is also its file name without ".csv".
inline constexpr const char* kOdometryStream = "odometry";
inline constexpr const char* kImuStream = "imu";
inline constexpr const char* kRgbdStream = "rgbd";
inline constexpr const char* kGroundTruthStream = "ground_truth";

inline std::string LaserStream(const std::string& sensor) { return "laser_" + sensor; }
inline std::string LaserFile(const std::string& sensor) { return LaserStream(sensor) + ".csv"; }

// Streams in merge rank order: events with equal stamps and no
// event_order.csv are merged lasers first (in dataset.yaml order), then
// odometry, imu, rgbd, ground truth.
inline std::vector<std::string> StreamNames(const std::vector<std::string>& laser_sensors) {
  std::vector<std::string> names;
  for (const auto& s : laser_sensors) names.push_back(LaserStream(s));
  for (const char* n : {kOdometryStream, kImuStream, kRgbdStream, kGroundTruthStream}) names.emplace_back(n);
  return names;
}

}  // namespace locstudio::native_layout
