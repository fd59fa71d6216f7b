#include "engine/io/native_dataset_rows.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "engine/io/csv_row.h"
#include "engine/io/native_dataset_layout.h"

namespace locstudio::native_internal {

namespace {

namespace nl = native_layout;

bool SameBits(const Pose2& a, const Pose2& b) {
  return std::bit_cast<std::uint64_t>(a.x()) == std::bit_cast<std::uint64_t>(b.x()) &&
         std::bit_cast<std::uint64_t>(a.y()) == std::bit_cast<std::uint64_t>(b.y()) &&
         std::bit_cast<std::uint64_t>(a.yaw()) == std::bit_cast<std::uint64_t>(b.yaw());
}

Status CheckFinite(const std::vector<double>& values, const std::string& what, Timestamp stamp) {
  for (double v : values) {
    if (!std::isfinite(v)) {
      return InvalidArgument(what + " at stamp " + std::to_string(stamp) + " ns holds a non-finite value (" +
                             FormatShortest(v) + "); the native format stores only finite numbers there");
    }
  }
  return Status::Ok();
}

std::string F(double v) { return FormatShortest(v); }
std::string F(float v) { return FormatShortest(v); }

Status AppendScan(const LaserScan& s, std::string* csv) {
  LS_RETURN_IF_ERROR(CheckFinite({static_cast<double>(s.angle_min_rad), static_cast<double>(s.angle_increment_rad),
                                  static_cast<double>(s.range_min_m), static_cast<double>(s.range_max_m),
                                  s.T_odom_base.x(), s.T_odom_base.y(), s.T_odom_base.yaw()},
                                 "laser scan '" + s.sensor + "'", s.stamp));
  *csv += std::to_string(s.stamp) + "," + F(s.angle_min_rad) + "," + F(s.angle_increment_rad) + "," + F(s.range_min_m) +
          "," + F(s.range_max_m) + "," + (s.has_odom_pose ? "1," : "0,") + F(s.T_odom_base.x()) + "," +
          F(s.T_odom_base.y()) + "," + F(s.T_odom_base.yaw());
  for (float r : s.ranges_m) *csv += "," + F(r);
  *csv += "\n";
  return Status::Ok();
}

Status AppendOdometry(const Odometry& o, std::string* csv) {
  LS_RETURN_IF_ERROR(CheckFinite({o.T_odom_base.x(), o.T_odom_base.y(), o.T_odom_base.yaw(), o.v_mps, o.omega_rps},
                                 "odometry", o.stamp));
  *csv += std::to_string(o.stamp) + "," + F(o.T_odom_base.x()) + "," + F(o.T_odom_base.y()) + "," +
          F(o.T_odom_base.yaw()) + "," + F(o.v_mps) + "," + F(o.omega_rps) + "\n";
  return Status::Ok();
}

Status AppendImu(const Imu& m, std::string* csv) {
  const auto& g = m.gyro_rps;
  const auto& a = m.accel_mps2;
  LS_RETURN_IF_ERROR(CheckFinite({g.x(), g.y(), g.z(), a.x(), a.y(), a.z()}, "imu sample", m.stamp));
  *csv += std::to_string(m.stamp) + "," + F(g.x()) + "," + F(g.y()) + "," + F(g.z()) + "," + F(a.x()) + "," + F(a.y()) +
          "," + F(a.z()) + (m.has_gyro ? ",1\n" : ",0\n");
  return Status::Ok();
}

Status AppendTruth(const GroundTruthPose& gt, std::string* csv) {
  const auto& t = gt.T_world_base.translation();
  const auto& q = gt.T_world_base.rotation();
  LS_RETURN_IF_ERROR(CheckFinite({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}, "ground truth", gt.stamp));
  *csv += std::to_string(gt.stamp) + "," + F(t.x()) + "," + F(t.y()) + "," + F(t.z()) + "," + F(q.x()) + "," +
          F(q.y()) + "," + F(q.z()) + "," + F(q.w()) + "\n";
  return Status::Ok();
}

}  // namespace

Status StreamIndex::Add(const SensorEvent& event, std::string* stream) {
  std::string name;
  if (const auto* s = std::get_if<LaserScan>(&event)) {
    if (!IsValidSensorName(s->sensor)) {
      return InvalidArgument("laser sensor name " + QuoteForMessage(s->sensor) +
                             " cannot be part of a file name (expected letters, digits, '_', '-', '.')");
    }
    auto [it, added] = laser_rank_.emplace(s->sensor, lasers_.size());
    if (added) lasers_.push_back({s->sensor, s->T_base_laser, 0});
    if (!SameBits(lasers_[it->second].T_base_laser, s->T_base_laser)) {
      return InvalidArgument("laser '" + s->sensor + "': scans have different T_base_laser (at stamp " +
                             std::to_string(s->stamp) + " ns); the native format stores one per sensor");
    }
    std::size_t& m = max_ranges_[s->sensor];
    m = std::max(m, s->ranges_m.size());
    name = nl::LaserStream(s->sensor);
  } else if (std::holds_alternative<Odometry>(event)) {
    name = nl::kOdometryStream;
  } else if (std::holds_alternative<Imu>(event)) {
    name = nl::kImuStream;
  } else if (std::holds_alternative<RgbdFrame>(event)) {
    name = nl::kRgbdStream;
  } else {
    name = nl::kGroundTruthStream;
  }
  // The default merge orders equal stamps by stream rank; record the order
  // explicitly when the log does otherwise.
  const std::size_t rank = std::holds_alternative<LaserScan>(event) ? laser_rank_.at(std::get<LaserScan>(event).sensor)
                                                                    : (1u << 30) + event.index();
  const Timestamp stamp = StampOf(event);
  if (!first_ && stamp == last_stamp_ && rank < last_rank_) needs_event_order_ = true;
  first_ = false;
  last_stamp_ = stamp;
  last_rank_ = rank;
  if (stream != nullptr) *stream = std::move(name);
  return Status::Ok();
}

std::string LaserHeader(std::size_t ranges) {
  std::string header = nl::kLaserFixedHeader;
  for (std::size_t i = 0; i < ranges; ++i) header += ",r" + std::to_string(i);
  return header + "\n";
}

Status AppendRow(const SensorEvent& event, const std::string& rgb, const std::string& depth, std::string* csv) {
  if (const auto* s = std::get_if<LaserScan>(&event)) return AppendScan(*s, csv);
  if (const auto* o = std::get_if<Odometry>(&event)) return AppendOdometry(*o, csv);
  if (const auto* m = std::get_if<Imu>(&event)) return AppendImu(*m, csv);
  if (const auto* f = std::get_if<RgbdFrame>(&event)) {
    *csv += std::to_string(f->stamp) + "," + std::to_string(f->depth_stamp) + "," + rgb + "," + depth + "\n";
    return Status::Ok();
  }
  return AppendTruth(std::get<GroundTruthPose>(event), csv);
}

std::string UniqueImageName(const char* folder, Timestamp stamp, std::set<std::string>* used) {
  std::string name = std::string(folder) + "/" + std::to_string(stamp) + ".png";
  for (int k = 1; !used->insert(name).second; ++k) {
    name = std::string(folder) + "/" + std::to_string(stamp) + "_" + std::to_string(k) + ".png";
  }
  return name;
}

Status CheckSensors(const SensorLog& log) {
  for (const auto& e : log.extrinsics) {
    const auto& t = e.T_base_sensor.translation();
    const auto& q = e.T_base_sensor.rotation();
    LS_RETURN_IF_ERROR(
        CheckFinite({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}, "extrinsics of '" + e.sensor + "'", 0));
  }
  if (log.has_camera) {
    const CameraInfo& c = log.camera;
    LS_RETURN_IF_ERROR(CheckFinite({c.fx, c.fy, c.cx, c.cy, c.depth_scale}, "camera intrinsics", 0));
    LS_RETURN_IF_ERROR(CheckFinite(c.distortion, "camera distortion", 0));
    if (c.width < 1 || c.height < 1 || c.width > (1 << 16) || c.height > (1 << 16) || c.distortion.size() > 14) {
      return InvalidArgument("camera: expected 1..65536 pixels a side and at most 14 distortion coefficients, got " +
                             std::to_string(c.width) + " x " + std::to_string(c.height) + " and " +
                             std::to_string(c.distortion.size()));
    }
  }
  return Status::Ok();
}

}  // namespace locstudio::native_internal
