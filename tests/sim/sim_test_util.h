#pragma once
// Shared helpers of the simulator tests.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "engine/sensors/sensor_log.h"
#include "engine/sim/scenario.h"

namespace locstudio::sim_testing {

// The repository root (LOCSTUDIO_SOURCE_DIR under ctest, else the build's).
inline std::filesystem::path SourceDir() {
  if (const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR"); env != nullptr && *env != '\0') return env;
  return LOCSTUDIO_SIM_TEST_SOURCE_DIR;
}

inline std::filesystem::path PresetDir(const std::string& preset) { return SourceDir() / "projects" / preset; }

inline const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names{"static-corridor", "dynamic-corridor", "long-featureless-corridor",
                                              "office-kidnap", "fast-textureless"};
  return names;
}

// A closed rectangular room [0, w] x [0, h] as four wall segments, noise
// off, one start waypoint; sensors at their defaults otherwise.
inline Scenario RoomScenario(double w, double h) {
  Scenario sc;
  sc.settings.duration_s = 2.0;
  sc.walls = {{{0, 0}, {w, 0}, ""}, {{w, 0}, {w, h}, ""}, {{w, h}, {0, h}, ""}, {{0, h}, {0, 0}, ""}};
  sc.waypoints = {{1.0, 1.0, 0.0, 0.0}};
  sc.lidar.range_sigma_m = 0.0;
  sc.lidar.dropout_probability = 0.0;
  return sc;
}

template <typename T>
bool SameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

inline bool SamePose2(const Pose2& a, const Pose2& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y()) && SameBits(a.yaw(), b.yaw());
}

inline bool SamePose3(const Pose3& a, const Pose3& b) {
  return a.rotation().coeffs() == b.rotation().coeffs() && a.translation() == b.translation();
}

inline bool SameImage(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels && a.type == b.type && a.data == b.data;
}

// Every event (images included) and every metadata field, bit for bit.
inline void ExpectSameLog(const SensorLog& a, const SensorLog& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.params, b.params);
  ASSERT_EQ(a.extrinsics.size(), b.extrinsics.size());
  for (std::size_t i = 0; i < a.extrinsics.size(); ++i) {
    EXPECT_EQ(a.extrinsics[i].sensor, b.extrinsics[i].sensor);
    EXPECT_TRUE(SamePose3(a.extrinsics[i].T_base_sensor, b.extrinsics[i].T_base_sensor));
  }
  EXPECT_EQ(a.has_camera, b.has_camera);
  EXPECT_TRUE(a.camera.width == b.camera.width && a.camera.height == b.camera.height && a.camera.fx == b.camera.fx &&
              a.camera.fy == b.camera.fy && a.camera.cx == b.camera.cx && a.camera.cy == b.camera.cy &&
              a.camera.depth_scale == b.camera.depth_scale);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].index(), b[i].index()) << "event " << i;
    if (const auto* s = std::get_if<LaserScan>(&a[i])) {
      const auto& t = std::get<LaserScan>(b[i]);
      ASSERT_TRUE(s->stamp == t.stamp && s->sensor == t.sensor && SameBits(s->angle_min_rad, t.angle_min_rad) &&
                  SameBits(s->angle_increment_rad, t.angle_increment_rad) && SameBits(s->range_min_m, t.range_min_m) &&
                  SameBits(s->range_max_m, t.range_max_m) && s->has_odom_pose == t.has_odom_pose &&
                  SamePose2(s->T_base_laser, t.T_base_laser) && SamePose2(s->T_odom_base, t.T_odom_base) &&
                  s->ranges_m.size() == t.ranges_m.size())
          << "scan " << i;
      ASSERT_EQ(std::memcmp(s->ranges_m.data(), t.ranges_m.data(), s->ranges_m.size() * sizeof(float)), 0)
          << "scan " << i;
    } else if (const auto* o = std::get_if<Odometry>(&a[i])) {
      const auto& p = std::get<Odometry>(b[i]);
      ASSERT_TRUE(o->stamp == p.stamp && SamePose2(o->T_odom_base, p.T_odom_base) && SameBits(o->v_mps, p.v_mps) &&
                  SameBits(o->omega_rps, p.omega_rps))
          << "odometry " << i;
    } else if (const auto* m = std::get_if<Imu>(&a[i])) {
      const auto& n = std::get<Imu>(b[i]);
      ASSERT_TRUE(m->stamp == n.stamp && m->gyro_rps == n.gyro_rps && m->accel_mps2 == n.accel_mps2 &&
                  m->has_gyro == n.has_gyro)
          << "imu " << i;
    } else if (const auto* g = std::get_if<GroundTruthPose>(&a[i])) {
      const auto& h = std::get<GroundTruthPose>(b[i]);
      ASSERT_TRUE(g->stamp == h.stamp && SamePose3(g->T_world_base, h.T_world_base)) << "ground truth " << i;
    } else if (const auto* f = std::get_if<RgbdFrame>(&a[i])) {
      const auto& fb = std::get<RgbdFrame>(b[i]);
      ASSERT_TRUE(f->stamp == fb.stamp && f->depth_stamp == fb.depth_stamp) << "rgbd " << i;
      auto rgb_a = f->Rgb(), rgb_b = fb.Rgb(), depth_a = f->Depth(), depth_b = fb.Depth();
      ASSERT_TRUE(rgb_a.ok() && rgb_b.ok() && depth_a.ok() && depth_b.ok()) << "rgbd " << i;
      ASSERT_TRUE(SameImage(**rgb_a, **rgb_b)) << "rgb image " << i;
      ASSERT_TRUE(SameImage(**depth_a, **depth_b)) << "depth image " << i;
    } else {
      FAIL() << "unexpected event kind at " << i;
    }
  }
}

}  // namespace locstudio::sim_testing
