#include "engine/io/carmen_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "tests/testing/mutations.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

constexpr double kDeg = M_PI / 180.0;

Expected<SensorLog> ReadText(const testing::TempDir& dir, const std::string& text,
                             const CarmenReadOptions& options = {}) {
  const std::string path = dir.File("log.txt");
  testing::WriteText(path, text);
  return ReadCarmenLog(path, options);
}

std::string Param(const SensorLog& log, const std::string& key) {
  const auto it = log.params.find(key);
  return it == log.params.end() ? "<none>" : it->second;
}

// True when `msg` contains "<path>:<digits>: " (a content error with its line).
bool NamesLine(const std::string& msg, const std::string& path) {
  for (std::size_t at = msg.find(path + ":"); at != std::string::npos; at = msg.find(path + ":", at + 1)) {
    std::size_t i = at + path.size() + 1, digits = 0;
    while (i < msg.size() && msg[i] >= '0' && msg[i] <= '9') ++i, ++digits;
    if (digits > 0 && msg.compare(i, 2, ": ") == 0) return true;
  }
  return false;
}

void ExpectPose(const Pose2& p, double x, double y, double yaw, double tol = 1e-12) {
  EXPECT_NEAR(p.x(), x, tol);
  EXPECT_NEAR(p.y(), y, tol);
  EXPECT_NEAR(AngleDiff(p.yaw(), yaw), 0.0, tol);
}

TEST(CarmenLogTest, ReadsEveryFieldOfEachMessageType) {
  testing::TempDir dir;
  const std::string text =
      "# message formats defined: PARAM SYNC ODOM FLASER RLASER TRUEPOS\n"
      "PARAM robot_frontlaser_offset 0.1 nohost 0\n"
      "PARAM robot_rearlaser_offset 0.2 1.5 host 1.5\n"
      "PARAM robot_front_laser_max 50\n"
      "\n"
      "ODOM 0.5 0.25 0.1 0.3 -0.2 0 10.0 pippo 10.5\n"
      "FLASER 3 1.5 2.5 60 1 2 0.5 0.5 0.25 0.1 10.6 pippo 10.75\n"
      "NEFF 10\n"
      "RLASER 2 3 4 5 6 1 0 0 0 11.0 pippo 11.25\n"
      "ROBOTLASER1 0 -1.5 3 0.75 20 0.01 0 5 1 2 3 4 5 2 9 9 3 4 1 2.9 4 1 0.3 0.1 0.5 0.2 0 11.5 host 11.5\n"
      "SYNC foo\n"
      "TRUEPOS 1 2 3 4 5 6 12.0 pippo 12.0\n";
  auto log = ReadText(dir, text);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->Count(SensorKind::kLaserScan), 3u);
  ASSERT_EQ(log->Count(SensorKind::kOdometry), 1u);
  ASSERT_EQ(log->Count(SensorKind::kGroundTruth), 3u);
  EXPECT_EQ(log->name, "log");

  const auto odom = log->All<Odometry>();
  EXPECT_EQ(odom[0]->stamp, 10'500'000'000);  // the logger timestamp, not the ipc one
  ExpectPose(odom[0]->T_odom_base, 0.5, 0.25, 0.1);
  EXPECT_DOUBLE_EQ(odom[0]->v_mps, 0.3);
  EXPECT_DOUBLE_EQ(odom[0]->omega_rps, -0.2);

  const auto scans = log->All<LaserScan>();
  const LaserScan& f = *scans[0];
  EXPECT_EQ(f.sensor, "front");
  EXPECT_EQ(f.stamp, 10'750'000'000);
  EXPECT_EQ(f.ranges_m, (std::vector<float>{1.5f, 2.5f, 60.0f}));
  EXPECT_FLOAT_EQ(f.angle_min_rad, static_cast<float>(-M_PI / 2));
  EXPECT_FLOAT_EQ(f.angle_increment_rad, static_cast<float>(M_PI / 2));  // pi/(n-1) for n = 3
  EXPECT_FLOAT_EQ(f.range_max_m, 50.0f);
  ExpectPose(f.T_base_laser, 0.1, 0.0, 0.0);
  ASSERT_TRUE(f.has_odom_pose);
  ExpectPose(f.T_odom_base, 0.5, 0.25, 0.1);

  const LaserScan& r = *scans[1];
  EXPECT_EQ(r.sensor, "rear");
  EXPECT_EQ(r.stamp, 11'250'000'000);
  EXPECT_EQ(r.ranges_m, (std::vector<float>{3.0f, 4.0f}));
  EXPECT_FLOAT_EQ(r.range_max_m, 80.0f);        // no robot_rear_laser_max
  ExpectPose(r.T_base_laser, -0.2, 0.0, M_PI);  // CARMEN: offset along theta + pi

  const LaserScan& n = *scans[2];
  EXPECT_EQ(n.sensor, "front");
  EXPECT_EQ(n.stamp, 11'500'000'000);
  EXPECT_FLOAT_EQ(n.angle_min_rad, -1.5f);
  EXPECT_FLOAT_EQ(n.angle_increment_rad, 0.75f);
  EXPECT_FLOAT_EQ(n.range_max_m, 20.0f);  // the line's own maximum range
  EXPECT_EQ(n.ranges_m, (std::vector<float>{1, 2, 3, 4, 5}));
  ExpectPose(n.T_odom_base, 2.9, 4.0, 1.0);

  // Laser pose vs odometry differs from line to line, so the mount is the
  // PARAM one and ground truth = laser pose * T_base_laser^-1.
  const auto gts = log->All<GroundTruthPose>();
  EXPECT_EQ(gts[0]->stamp, f.stamp);
  ExpectPose(gts[0]->T_world_base.ToPose2(), 1 - 0.1 * std::cos(0.5), 2 - 0.1 * std::sin(0.5), 0.5, 1e-9);
  // The single rear line is trivially "laser pose = odom (+) constant": its pose fields
  // are read as odometry plus mount, so the base is at the odometry pose.
  ExpectPose(gts[1]->T_world_base.ToPose2(), 0.0, 0.0, 0.0, 1e-9);
  ExpectPose(gts[2]->T_world_base.ToPose2(), 3 - 0.1 * std::cos(1.0), 4 - 0.1 * std::sin(1.0), 1.0, 1e-9);

  EXPECT_EQ(Param(*log, "robot_frontlaser_offset"), "0.1");
  EXPECT_EQ(Param(*log, "robot_front_laser_max"), "50");
  EXPECT_EQ(Param(*log, "locstudio.skipped.NEFF"), "1");
  EXPECT_EQ(Param(*log, "locstudio.skipped.SYNC"), "1");
  EXPECT_EQ(Param(*log, "locstudio.skipped.TRUEPOS"), "1");
  EXPECT_EQ(Param(*log, "locstudio.skipped.comment"), "1");
  EXPECT_EQ(Param(*log, "locstudio.skipped.blank"), "1");
  EXPECT_EQ(Param(*log, "locstudio.timestamps"), "as_logged");
  EXPECT_EQ(Param(*log, "locstudio.odom_anchors"), "0");  // the ODOM before FLASER is not right before NEFF
}

std::string Flaser(int n, double stamp, double x = 0, double y = 0, double th = 0, double ox = 0, double oy = 0,
                   double oth = 0) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " 1.0";
  char buf[256];
  std::snprintf(buf, sizeof(buf), " %.9g %.9g %.9g %.9g %.9g %.9g %.6f pippo %.6f\n", x, y, th, ox, oy, oth, stamp,
                stamp);
  return s + buf;
}

TEST(CarmenLogTest, RawOdometryIsChainedAcrossReanchoringLines) {
  testing::TempDir dir;
  // The robot drives +x; odometry says 1.0 m to the scan, where the correction
  // tool moves the logged frame by +0.5 m in y (the corrected pose), then
  // odometry goes on 0.4 m from there.
  const std::string text =
      "ODOM 0 0 0 0 0 0 1.0 pippo 1.0\n"
      "ODOM 1.0 0 0 0 0 0 2.0 pippo 2.0\n"
      "FLASER 1 2.0 1.0 0.5 0 1.0 0.5 0 2.0 pippo 2.0\n"
      "ODOM 1.0 0.5 0 0 0 0 0 pippo 0\n"
      "NEFF 10\n"
      "ODOM 1.4 0.5 0 0 0 0 3.0 pippo 3.0\n"
      "FLASER 1 2.0 1.4 0.5 0 1.4 0.5 0 3.0 pippo 3.0\n";
  auto log = ReadText(dir, text);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const auto odom = log->All<Odometry>();
  ASSERT_EQ(odom.size(), 3u);  // the anchor line is dropped
  ExpectPose(odom[0]->T_odom_base, 0.0, 0.0, 0.0);
  ExpectPose(odom[1]->T_odom_base, 1.0, 0.0, 0.0);
  ExpectPose(odom[2]->T_odom_base, 1.4, 0.0, 0.0);  // raw: the +0.5 m correction is not odometry
  const auto scans = log->All<LaserScan>();
  ASSERT_EQ(scans.size(), 2u);
  ExpectPose(scans[0]->T_odom_base, 1.0, 0.0, 0.0);
  ExpectPose(scans[1]->T_odom_base, 1.4, 0.0, 0.0);
  // The corrected poses stay the ground truth.
  const auto gt = log->All<GroundTruthPose>();
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_NEAR(gt[1]->T_world_base.translation().y(), 0.5, 1e-12);
}

TEST(CarmenLogTest, FlaserBeamGeometryFollowsCarmenReadlogGuesses) {
  testing::TempDir dir;
  const std::map<int, double> increments = {{180, kDeg},       {181, kDeg},        {360, 0.5 * kDeg},
                                            {361, 0.5 * kDeg}, {401, 0.25 * kDeg}, {5, M_PI / 4}};
  for (const auto& [n, inc] : increments) {
    auto log = ReadText(dir, Flaser(n, 1.0));
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    const LaserScan& s = *log->All<LaserScan>()[0];
    EXPECT_EQ(s.ranges_m.size(), static_cast<std::size_t>(n));
    EXPECT_FLOAT_EQ(s.angle_min_rad, static_cast<float>(-M_PI / 2)) << n;
    EXPECT_FLOAT_EQ(s.angle_increment_rad, static_cast<float>(inc)) << n;
    EXPECT_FLOAT_EQ(s.range_max_m, 80.0f);
  }
}

TEST(CarmenLogTest, MountIsRecoveredWhenLaserPoseIsOdometryPlusAConstantOffset) {
  testing::TempDir dir;
  // MRPT's exports: laser pose = odom (+) (0.2, 0, 0), no PARAM lines.
  std::string text;
  for (int k = 0; k < 4; ++k) {
    const Pose2 odom(k * 0.5, 0.1 * k, 0.4 * k);
    const Pose2 laser = odom * Pose2(0.2, 0.0, 0.0);
    text += Flaser(3, 1.0 + k, laser.x(), laser.y(), laser.yaw(), odom.x(), odom.y(), odom.yaw());
  }
  auto log = ReadText(dir, text);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const auto scans = log->All<LaserScan>();
  ASSERT_EQ(scans.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) ExpectPose(scans[k]->T_base_laser, 0.2, 0.0, 0.0, 1e-7);
  // The pose fields are only the odometry plus the mount: no ground truth.
  EXPECT_EQ(log->Count(SensorKind::kGroundTruth), 0u);
  EXPECT_NE(Param(*log, "locstudio.ground_truth").find("none"), std::string::npos);
  // Unless the caller says they are ground truth: then they are the base's poses.
  CarmenReadOptions as_truth;
  as_truth.scan_poses = CarmenScanPoses::kGroundTruth;
  log = ReadText(dir, text, as_truth);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const auto gts = log->All<GroundTruthPose>();
  ASSERT_EQ(gts.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    ExpectPose(gts[k]->T_world_base.ToPose2(), k * 0.5, 0.1 * k, 0.4 * k, 1e-7);  // the base, not the laser
  }
}

TEST(CarmenLogTest, PoseFieldsThatAreNotJustOdometryAreGroundTruth) {
  testing::TempDir dir;
  // A log whose pose fields drift away from the odometry (a corrected or
  // simulated log without anchor lines): the poses are ground truth.
  std::string text;
  for (int k = 0; k < 4; ++k) {
    const Pose2 odom(k * 0.5, 0.0, 0.0);
    const Pose2 truth(k * 0.52, 0.01 * k * k, 0.05 * k);
    text += Flaser(3, 1.0 + k, truth.x(), truth.y(), truth.yaw(), odom.x(), odom.y(), odom.yaw());
  }
  auto log = ReadText(dir, text);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->Count(SensorKind::kGroundTruth), 4u);
  CarmenReadOptions as_odometry;
  as_odometry.scan_poses = CarmenScanPoses::kOdometry;
  log = ReadText(dir, text, as_odometry);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->Count(SensorKind::kGroundTruth), 0u);
}

TEST(CarmenLogTest, CorrectedLogStampsAreRepairedAndAnchorsTakeTheScanStamp) {
  testing::TempDir dir;
  const std::string text =
      "ODOM 0 0 0 0 0 0 1.0 pippo 1.0\n"
      "FLASER 1 2.0 0 0 0 0 0 0 1.0 pippo 1.0\n"
      "ODOM 0 0 0 0 0 0 0 pippo 3.65796e-86\n"  // re-anchor line: garbage stamp
      "NEFF 10\n"
      "ODOM 0.1 0 0 0 0 0 0.9 pippo 0.9\n"  // backwards
      "ODOM 0.2 0 0 0 0 0 1.2 pippo 1.2\n"
      "FLASER 1 2.0 0 0 0 0 0 0 1.1 pippo 1.1\n"  // backwards
      "ODOM 0.2 0 0 0 0 0 0 pippo 0\n"            // zero after non-zero
      "ODOM 0.3 0 0 0 0 0 1.5 pippo 1.5\n";
  CarmenReadOptions keep_anchors;
  keep_anchors.raw_odometry = false;
  auto log = ReadText(dir, text, keep_anchors);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  std::vector<Timestamp> stamps;
  for (const SensorEvent& e : *log) {
    if (!std::holds_alternative<GroundTruthPose>(e)) stamps.push_back(StampOf(e));
  }
  const std::vector<Timestamp> expected = {1'000'000'000, 1'000'000'000, 1'000'000'000, 1'001'000'000,
                                           1'200'000'000, 1'201'000'000, 1'202'000'000, 1'500'000'000};
  EXPECT_EQ(stamps, expected);
  EXPECT_EQ(Param(*log, "locstudio.timestamps"), "repaired");
  EXPECT_EQ(Param(*log, "locstudio.timestamps_repaired"), "3");
  EXPECT_EQ(Param(*log, "locstudio.odom_anchors"), "1");
}

TEST(CarmenLogTest, ZeroOrCoarseStampsAreSynthesizedAtANominalRate) {
  testing::TempDir dir;
  for (const char* stamp : {"0", "1.01893e+09"}) {
    std::string text;
    for (int k = 0; k < 3; ++k) {
      text += std::string("ODOM 0 0 0 0 0 0 0 pippo ") + stamp + "\nFLASER 1 2 0 0 0 0 0 0 0 pippo " + stamp + "\n";
    }
    text += "ODOM 0 0 0 0 0 0 0 pippo 5.5\nNEFF 3\n";  // an anchor's garbage stamp is not a clock
    CarmenReadOptions keep_anchors;
    keep_anchors.raw_odometry = false;
    auto log = ReadText(dir, text, keep_anchors);
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    std::vector<Timestamp> stamps;
    for (const SensorEvent& e : *log) {
      if (!std::holds_alternative<GroundTruthPose>(e)) stamps.push_back(StampOf(e));
    }
    const std::vector<Timestamp> expected = {0,           100'000'000, 200'000'000, 300'000'000,
                                             400'000'000, 500'000'000, 500'000'000};
    EXPECT_EQ(stamps, expected) << stamp;
    EXPECT_EQ(Param(*log, "locstudio.timestamps"), "synthesized");
  }
}

TEST(CarmenLogTest, LeadingZeroStampsOfASimulatedLogAreKept) {
  testing::TempDir dir;
  auto log = ReadText(dir, Flaser(2, 0.0) + Flaser(2, 0.1) + Flaser(2, 0.2));
  ASSERT_TRUE(log.ok());
  const auto scans = log->All<LaserScan>();
  EXPECT_EQ(scans[0]->stamp, 0);
  EXPECT_EQ(scans[2]->stamp, 200'000'000);
  EXPECT_EQ(Param(*log, "locstudio.timestamps"), "as_logged");
}

TEST(CarmenLogTest, RearLaserCanBeDropped) {
  testing::TempDir dir;
  CarmenReadOptions options;
  options.keep_rear_laser = false;
  auto log = ReadText(dir, Flaser(2, 1.0) + "RLASER 2 3 4 5 6 1 0 0 0 1.0 pippo 1.0\n", options);
  ASSERT_TRUE(log.ok());
  EXPECT_EQ(log->Count(SensorKind::kLaserScan), 1u);
  EXPECT_EQ(Param(*log, "locstudio.skipped.RLASER"), "1");
}

TEST(CarmenLogTest, MalformedLinesAreErrorsNamingFileAndLine) {
  testing::TempDir dir;
  const std::string path = dir.File("log.txt");
  const std::map<std::string, std::string> cases = {
      {"FLASER 1000000000000 1 2 3 0 0 0 0 0 0 1 h 1\n", "count between 0 and"},  // must not allocate 4 TB
      {"FLASER 999999999999 1 2 3 0 0 0 0 0 0 1 h 1\n", "count between 0 and"},
      {"FLASER 3 1 x 3 0 0 0 0 0 0 1 h 1\n", "range 1: expected a number in [0, 1e+06], got 'x'"},
      {"FLASER 3 1 -2 3 0 0 0 0 0 0 1 h 1\n", "range 1"},
      {"FLASER 3 1 2 3 0 0 0 0 0 1 h 1\n", "expected 14 fields for 3 readings, got 13"},
      {"ODOM 1 2 3 0 0 0 1 h nan\n", "logger timestamp: expected seconds, got 'nan'"},
      {"ODOM 1 2 3 0 0 0 1 h\n", "expected 10 fields"},
      {"ROBOTLASER1 0 -1.5 3 0.75 20 0.01 0 2 1 2 99 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n", "number of remissions"},
      {"PARAM lonely\n", "PARAM: expected 'PARAM name value'"},
  };
  for (const auto& [line, what] : cases) {
    testing::WriteText(path, "# header\n" + line);
    const auto log = ReadCarmenLog(path);
    ASSERT_FALSE(log.ok()) << line;
    EXPECT_EQ(log.status().code(), StatusCode::kParseError) << line;
    EXPECT_NE(log.status().message().find(path + ":2: "), std::string::npos) << log.status().message();
    EXPECT_NE(log.status().message().find(what), std::string::npos) << log.status().message();
  }
  testing::WriteText(path, "PARAM robot_front_laser_max -3\n" + Flaser(1, 1.0));
  EXPECT_NE(ReadCarmenLog(path).status().message().find(path + ":1: PARAM robot_front_laser_max"), std::string::npos);
  testing::WriteText(path, "just some text\n");
  EXPECT_NE(ReadCarmenLog(path).status().message().find("not a CARMEN log"), std::string::npos);
  EXPECT_EQ(ReadCarmenLog(dir.File("missing.log")).status().code(), StatusCode::kNotFound);
}

TEST(CarmenLogTest, MutatedLogsGiveAValueOrAnErrorNamingFileAndLine) {
  testing::TempDir dir;
  const std::string valid = "PARAM robot_frontlaser_offset 0.1 nohost 0\n" + Flaser(4, 1.0, 1, 2, 0.5, 1, 2, 0.5) +
                            "ODOM 1 2 0.5 0 0 0 0 pippo 0\nNEFF 10\nODOM 1.1 2 0.5 0.1 0 0 1.1 pippo 1.1\n" +
                            "RLASER 2 3 4 5 6 1 0 0 0 1.2 pippo 1.2\n" +
                            "ROBOTLASER1 0 -1.5 3 0.75 20 0.01 0 2 1 2 1 9 0 0 0 0 0 0 0 0 0 0 0 1.3 h 1.3\n" +
                            Flaser(4, 1.4);
  const std::string path = dir.File("fuzz.log");
  int values = 0, errors = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const testing::Mutation& m : testing::Mutate(valid, seed)) {
      testing::WriteText(path, m.text);
      const auto log = ReadCarmenLog(path);
      if (log.ok()) {
        ++values;
        Timestamp prev = std::numeric_limits<Timestamp>::min();
        for (const SensorEvent& e : *log) {
          EXPECT_GE(StampOf(e), prev) << m.name;
          prev = StampOf(e);
        }
        continue;
      }
      ++errors;
      const std::string& msg = log.status().message();
      EXPECT_NE(msg.find(path), std::string::npos) << m.name << ": " << msg;
      if (log.status().code() == StatusCode::kParseError && msg.find("not a CARMEN log") == std::string::npos) {
        EXPECT_TRUE(NamesLine(msg, path)) << m.name << ": " << msg;
      }
    }
  }
  EXPECT_GT(values, 0);
  EXPECT_GT(errors, 0);
}

void ExpectSameScan(const LaserScan& a, const LaserScan& b) {
  EXPECT_EQ(a.stamp, b.stamp);
  EXPECT_EQ(a.sensor, b.sensor);
  EXPECT_EQ(a.angle_min_rad, b.angle_min_rad);
  EXPECT_EQ(a.angle_increment_rad, b.angle_increment_rad);
  EXPECT_EQ(a.range_max_m, b.range_max_m);
  EXPECT_EQ(a.ranges_m, b.ranges_m);
  ExpectPose(a.T_base_laser, b.T_base_laser.x(), b.T_base_laser.y(), b.T_base_laser.yaw(), 0.0);
  ExpectPose(a.T_odom_base, b.T_odom_base.x(), b.T_odom_base.y(), b.T_odom_base.yaw(), 0.0);
}

TEST(CarmenLogTest, WriteThenReadGivesTheSameLog) {
  SensorLog log;
  log.params["robot_length"] = "0.54";
  log.params["description"] = "has spaces";  // cannot be a PARAM value: written as a comment
  for (int k = 0; k < 6; ++k) {
    const Timestamp t = 1'000'000'000 + k * 200'000'000 + (k == 3 ? 7 : 0);  // one stamp with ns digits
    Odometry o;
    o.stamp = t;
    o.T_odom_base = Pose2(0.1 * k, -0.05 * k, 0.3 * k);
    o.v_mps = 0.5;
    o.omega_rps = -0.125;
    log.Add(o);
    LaserScan s;
    s.stamp = t;
    s.sensor = k == 4 ? "rear" : "front";
    s.angle_min_rad = static_cast<float>(-M_PI / 2);
    s.angle_increment_rad = static_cast<float>(M_PI / 180);
    s.range_max_m = k == 4 ? 30.0f : 50.0f;
    s.ranges_m.assign(181, 1.25f + 0.1f * static_cast<float>(k));
    s.ranges_m[7] = 50.0f;
    s.T_base_laser = k == 4 ? Pose2(-0.2, 0.0, M_PI) : Pose2(0.15, 0.03, 0.01);  // front: not an x-only offset
    s.has_odom_pose = true;
    s.T_odom_base = o.T_odom_base;
    if (k == 5) {  // a 270-degree scanner: not FLASER geometry
      s.angle_min_rad = -2.35619449f;
      s.angle_increment_rad = 0.00436332313f;
      s.ranges_m.assign(1081, 3.5f);
    }
    log.Add(s);
    GroundTruthPose g;
    g.stamp = t;
    g.T_world_base = Pose3::FromPose2(Pose2(1.0 + 0.1 * k, 2.0, 0.3 * k + 0.02));
    log.Add(g);
  }
  testing::TempDir dir;
  for (const char* name : {"out.log", "out.log.gz"}) {
    const std::string path = dir.File(name);
    ASSERT_TRUE(WriteCarmenLog(path, log).ok());
    auto back = ReadCarmenLog(path);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    ASSERT_EQ(back->size(), log.size());
    for (std::size_t i = 0; i < log.size(); ++i) {
      ASSERT_EQ(KindOf((*back)[i]), KindOf(log[i])) << i;
      EXPECT_EQ(StampOf((*back)[i]), StampOf(log[i])) << i;
      if (const auto* s = std::get_if<LaserScan>(&log[i])) ExpectSameScan(std::get<LaserScan>((*back)[i]), *s);
      if (const auto* o = std::get_if<Odometry>(&log[i])) {
        const auto& b = std::get<Odometry>((*back)[i]);
        ExpectPose(b.T_odom_base, o->T_odom_base.x(), o->T_odom_base.y(), o->T_odom_base.yaw(), 0.0);
        EXPECT_EQ(b.v_mps, o->v_mps);
        EXPECT_EQ(b.omega_rps, o->omega_rps);
      }
      if (const auto* g = std::get_if<GroundTruthPose>(&log[i])) {
        const Pose2 want = g->T_world_base.ToPose2();
        ExpectPose(std::get<GroundTruthPose>((*back)[i]).T_world_base.ToPose2(), want.x(), want.y(), want.yaw(), 1e-12);
      }
    }
    EXPECT_EQ(Param(*back, "robot_length"), "0.54");
    EXPECT_EQ(Param(*back, "description"), "<none>");
    EXPECT_EQ(Param(*back, "robot_rearlaser_offset"), "0.2");
    EXPECT_EQ(Param(*back, "locstudio.timestamps"), "as_logged");
  }
}

// ---- real data ---------------------------------------------------------

struct Expect {
  std::size_t scans;
  std::size_t beams;
  bool synthesized;  // the log's clock is unusable (all zero, rounded, wrapped)
};

TEST(CarmenLogTest, EveryRealCarmenLogLoadsWithTheRightScanCountsAndMonotonicStamps) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  // Scan (FLASER line) counts and beam counts counted independently with zcat | awk.
  const std::map<std::string, Expect> expected = {
      {"acapulco-corrected", {861, 181, false}},        {"aces-corrected", {440, 180, false}},
      {"belgioioso-corrected", {395, 361, true}},       {"csail-corrected", {406, 361, true}},
      {"edmonton-corrected", {340, 180, false}},        {"fhw-corrected", {488, 180, false}},
      {"freiburg-079-corrected", {4791, 360, false}},   {"freiburg-101-corrected", {292, 360, false}},
      {"freiburg-campus-corrected", {2008, 360, true}}, {"infinite-corridor-corrected", {1941, 180, true}},
      {"intel-corrected", {910, 180, false}},           {"orebro-corrected", {237, 181, true}},
      {"seattle-corrected", {241, 361, false}},
  };
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::DataPath("carmen"))) {
    const std::string path = entry.path().string();
    if (path.size() < 7 || path.compare(path.size() - 7, 7, ".log.gz") != 0) continue;
    ++files;
    auto log = ReadCarmenLog(path);
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    const auto scans = log->All<LaserScan>();
    ASSERT_FALSE(scans.empty()) << path;
    Timestamp prev = std::numeric_limits<Timestamp>::min();
    for (const SensorEvent& e : *log) {
      ASSERT_GE(StampOf(e), prev) << path;
      prev = StampOf(e);
    }
    const auto it = expected.find(log->name);
    ASSERT_NE(it, expected.end()) << "no expectation for " << log->name;
    EXPECT_EQ(scans.size(), it->second.scans) << log->name;
    EXPECT_EQ(log->Count(SensorKind::kGroundTruth), scans.size()) << log->name;
    for (const LaserScan* s : scans) ASSERT_EQ(s->ranges_m.size(), it->second.beams) << log->name;
    EXPECT_EQ(Param(*log, "locstudio.timestamps") == "synthesized", it->second.synthesized) << log->name;
    EXPECT_EQ(Param(*log, "locstudio.odom_anchors"), Param(*log, "locstudio.skipped.NEFF")) << log->name;
    std::printf(
        "%-28s scans %5zu odom %6zu beams %zu range_max %.2f mount x %.2f duration %8.2f s stamps %s (%s repaired)\n",
        log->name.c_str(), scans.size(), log->Count(SensorKind::kOdometry), scans[0]->ranges_m.size(),
        static_cast<double>(scans[0]->range_max_m), scans[0]->T_base_laser.x(), StampToSeconds(log->DurationNs()),
        Param(*log, "locstudio.timestamps").c_str(), Param(*log, "locstudio.timestamps_repaired").c_str());
  }
  EXPECT_EQ(files, expected.size());
  // intel's clock is usable: the repaired log still spans its 2691 s.
  std::vector<double> fractions;
  auto intel = ReadCarmenLog(testing::DataPath("carmen/intel-corrected.log.gz").string(), {},
                             [&](double f, std::string_view) { fractions.push_back(f); });
  ASSERT_TRUE(intel.ok());
  ASSERT_GE(fractions.size(), 3u);  // 15k lines: a report every 4096 lines, then 1
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_EQ(fractions.back(), 1.0);
  EXPECT_NEAR(StampToSeconds(intel->DurationNs()), 2691.29 - 0.000246, 0.5);
  EXPECT_FLOAT_EQ(intel->All<LaserScan>()[0]->angle_increment_rad, static_cast<float>(kDeg));
}

TEST(CarmenLogTest, MrptExportsLoadWithTheirLaserMount) {
  LS_REQUIRE_DATA("mrpt/localization_demo_flaser.clf.gz");
  struct Case {
    const char* file;
    std::size_t scans;
    double mount_x;
  };
  for (const Case& c :
       {Case{"mrpt/localization_demo_flaser.clf.gz", 37, 0.78}, Case{"mrpt/simul_flaser.clf.gz", 1733, 0.2},
        Case{"mrpt/range_030_bearing_015_flaser.clf.gz", 1460, 0.2}}) {
    auto log = ReadCarmenLog(testing::DataPath(c.file).string());
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    const auto scans = log->All<LaserScan>();
    ASSERT_EQ(scans.size(), c.scans) << c.file;
    EXPECT_EQ(log->Count(SensorKind::kOdometry), c.scans) << c.file;
    EXPECT_EQ(scans[0]->ranges_m.size(), 361u);
    EXPECT_FLOAT_EQ(scans[0]->angle_increment_rad, static_cast<float>(0.5 * kDeg));
    ExpectPose(scans[0]->T_base_laser, c.mount_x, 0.0, 0.0, 2e-3);
    EXPECT_EQ(Param(*log, "locstudio.timestamps"), "as_logged") << c.file;
    // x y theta are odometry plus the mount in these exports, not ground truth.
    EXPECT_EQ(log->Count(SensorKind::kGroundTruth), 0u) << c.file;
    std::printf("%-44s scans %zu duration %.3f s mount (%.4f, %.4f, %.4f)\n", c.file, scans.size(),
                StampToSeconds(log->DurationNs()), scans[0]->T_base_laser.x(), scans[0]->T_base_laser.y(),
                scans[0]->T_base_laser.yaw());
  }
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

TEST(CarmenLogTest, IntelRawOdometryDriftsFromTheCorrectedPosesWithoutJumps) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  auto log = ReadCarmenLog(testing::DataPath("carmen/intel-corrected.log.gz").string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const auto odom = log->All<Odometry>();
  EXPECT_EQ(odom.size(), 14541u - 910u);  // one anchor line per scan dropped
  double largest_step = 0.0;
  for (std::size_t i = 1; i < odom.size(); ++i) {
    const Pose2 d = odom[i - 1]->T_odom_base.Inverse() * odom[i]->T_odom_base;
    largest_step = std::max(largest_step, std::hypot(d.x(), d.y()));
  }
  EXPECT_LT(largest_step, 0.5);  // the robot moves < 0.5 m between ODOM lines
  const auto scans = log->All<LaserScan>();
  const auto gt = log->All<GroundTruthPose>();
  const Pose2 last_gt = gt.back()->T_world_base.ToPose2();
  const Pose2 last_odom = scans.back()->T_odom_base;
  // Raw odometry is not the corrected trajectory: it drifts by metres.
  EXPECT_GT(std::hypot(last_gt.x() - last_odom.x(), last_gt.y() - last_odom.y()), 1.0);
  EXPECT_EQ(log->params.at("locstudio.odometry"), "raw, chained over 910 anchors");
}

}  // namespace
}  // namespace locstudio
