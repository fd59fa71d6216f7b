#include "engine/sim/robot_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

Scenario Square(const std::string& turn) {
  Scenario sc = sim_testing::RoomScenario(12, 12);
  sc.waypoints = {{1, 1, 0, 0}, {10, 1, 1.5, 0}, {10, 10, 0, 0}, {1, 10, 0, 0}};
  sc.robot.turn = turn;
  sc.robot.speed_mps = 0.8;
  sc.robot.max_accel_mps2 = 0.5;
  return sc;
}

double DistanceToPath(const MotionState& st, const Scenario& sc) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < sc.waypoints.size(); ++i) {
    const Eigen::Vector2d a(sc.waypoints[i].x_m, sc.waypoints[i].y_m),
        b(sc.waypoints[i + 1].x_m, sc.waypoints[i + 1].y_m);
    const Eigen::Vector2d p = st.T_world_base.translation();
    const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * (b - a) - p).norm());
  }
  return best;
}

TEST(RobotMotionTest, InPlaceTurnsStopExactlyAtEachWaypointAndRespectLimits) {
  const Scenario sc = Square("in_place");
  const RobotMotion m = RobotMotion::Plan(sc);
  const double end = m.PathEndTime();
  EXPECT_GT(end, 27.0 / 1.5);
  std::vector<double> closest(sc.waypoints.size(), 1e9);
  double v_max_first = 0, v_max_rest = 0;
  for (double t = 0; t <= end + 1; t += 0.005) {
    const MotionState st = m.StateAt(t);
    ASSERT_LE(std::abs(st.accel_mps2), sc.robot.max_accel_mps2 + 1e-9);
    ASSERT_LE(std::abs(st.omega_rps), sc.robot.turn_rate_rps + 1e-9);
    ASSERT_LT(DistanceToPath(st, sc), 1e-9) << "t = " << t;  // straight lines only
    if (st.v_mps > 1e-12) {
      ASSERT_LT(std::abs(st.omega_rps), 1e-12) << "drives and turns at once, t = " << t;
    }
    for (std::size_t i = 0; i < sc.waypoints.size(); ++i) {
      closest[i] =
          std::min(closest[i],
                   (st.T_world_base.translation() - Eigen::Vector2d(sc.waypoints[i].x_m, sc.waypoints[i].y_m)).norm());
    }
    // The first segment has its own, faster speed.
    if (st.T_world_base.y() < 1.0 + 1e-9)
      v_max_first = std::max(v_max_first, st.v_mps);
    else
      v_max_rest = std::max(v_max_rest, st.v_mps);
  }
  for (double c : closest) EXPECT_LT(c, 1e-9);
  EXPECT_NEAR(v_max_first, 1.5, 1e-9);
  EXPECT_NEAR(v_max_rest, 0.8, 1e-9);
  const MotionState last = m.StateAt(end + 5);
  EXPECT_NEAR(last.T_world_base.x(), 1.0, 1e-9);
  EXPECT_NEAR(last.T_world_base.y(), 10.0, 1e-9);
  EXPECT_EQ(last.v_mps, 0.0);
  EXPECT_EQ(last.next_waypoint, -1);
}

TEST(RobotMotionTest, SmoothTurnsKeepMovingOnArcsWithinTheLateralLimit) {
  Scenario sc = Square("smooth");
  sc.robot.turn_radius_m = 1.0;
  sc.robot.max_lateral_accel_mps2 = 0.4;
  const RobotMotion m = RobotMotion::Plan(sc);
  const double end = m.PathEndTime();
  double min_v_inside = 1e9, max_lateral = 0;
  Pose2 prev = m.PoseAt(0);
  for (double t = 0.005; t < end; t += 0.005) {
    const MotionState st = m.StateAt(t);
    if (t > 3 && t < end - 3) min_v_inside = std::min(min_v_inside, st.v_mps);
    max_lateral = std::max(max_lateral, std::abs(st.v_mps * st.omega_rps));
    // Heading follows the direction of travel (no skidding).
    const Eigen::Vector2d d = st.T_world_base.translation() - prev.translation();
    if (d.norm() > 1e-4) {
      const double mid_yaw = prev.yaw() + 0.5 * AngleDiff(st.T_world_base.yaw(), prev.yaw());
      ASSERT_LT(std::abs(AngleDiff(std::atan2(d.y(), d.x()), mid_yaw)), 1e-2) << "t = " << t;
    }
    prev = st.T_world_base;
  }
  EXPECT_GT(min_v_inside, 0.3);  // never stops at the corners
  EXPECT_LE(max_lateral, 0.4 + 1e-9);
  EXPECT_GT(max_lateral, 0.35);  // sqrt(0.4 * 1.0) = 0.63 m/s on the arcs
  EXPECT_NEAR(m.PoseAt(end).x(), 1.0, 1e-6);
  EXPECT_NEAR(m.PoseAt(end).y(), 10.0, 1e-6);
}

TEST(RobotMotionTest, KidnapJumpsTheGroundTruthButNotTheOdometry) {
  Scenario sc = Square("in_place");
  sc.settings.duration_s = 60.0;
  sc.kidnaps = {{6.0, Pose2(10.0, 5.0, M_PI / 2), -1}};
  sc.odometry.alpha1 = sc.odometry.alpha2 = sc.odometry.alpha3 = sc.odometry.alpha4 = 0.0;
  auto r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->kidnaps.size(), 1u);
  const KidnapEvent& k = r->kidnaps[0];
  EXPECT_EQ(k.stamp, 6'000'000'000);
  EXPECT_NEAR(k.T_world_base_before.y(), 1.0, 1e-9);  // still on the first segment
  EXPECT_EQ(k.T_world_base_after.x(), 10.0);

  const auto truth = r->log.All<GroundTruthPose>();
  const auto odom = r->log.All<Odometry>();
  int jumps = 0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double step = (truth[i]->T_world_base.translation() - truth[i - 1]->T_world_base.translation()).norm();
    if (step > 1.0) {
      ++jumps;
      EXPECT_EQ(truth[i]->stamp, k.stamp);
      EXPECT_NEAR(truth[i]->T_world_base.translation().x(), 10.0, 1e-12);
      EXPECT_NEAR(truth[i]->T_world_base.translation().y(), 5.0, 1e-12);
    }
  }
  EXPECT_EQ(jumps, 1);
  // Odometry: every increment is at most one control step of driving, and
  // chaining them reproduces what the wheels drove (noise is off).
  for (std::size_t i = 1; i < odom.size(); ++i) {
    const Pose2 d = odom[i - 1]->T_odom_base.Inverse() * odom[i]->T_odom_base;
    ASSERT_LT(d.translation().norm(), 1.5 * 0.02 + 1e-9) << "odometry jumped at " << odom[i]->stamp;
  }
  const RobotMotion motion = RobotMotion::Plan(sc);
  const Pose2 driven = motion.DrivenMotion(0.0, 20.0);
  const std::size_t at20 = 20 * 50;  // odometry at 50 Hz
  ASSERT_EQ(odom[at20]->stamp, 20'000'000'000);
  EXPECT_NEAR(odom[at20]->T_odom_base.x(), driven.x(), 1e-9);
  EXPECT_NEAR(odom[at20]->T_odom_base.y(), driven.y(), 1e-9);
  // After the kidnap the robot heads on for the waypoint it was going to,
  // (10, 1), then on to the end of the path.
  EXPECT_NEAR(motion.PoseAt(sc.settings.duration_s).x(), 1.0, 1e-6);
  EXPECT_NEAR(motion.PoseAt(sc.settings.duration_s).y(), 10.0, 1e-6);
  double min_to_wp1 = 1e9;
  for (double t = 6.0; t < 20; t += 0.01) {
    min_to_wp1 = std::min(min_to_wp1, (motion.PoseAt(t).translation() - Eigen::Vector2d(10, 1)).norm());
  }
  EXPECT_LT(min_to_wp1, 1e-6);
}

TEST(RobotMotionTest, KidnapResumeChoosesTheNextWaypoint) {
  Scenario sc = Square("in_place");
  sc.kidnaps = {{3.0, Pose2(5.0, 5.0, 0.0), 3}};
  const RobotMotion m = RobotMotion::Plan(sc);
  double min_to_wp1 = 1e9;
  for (double t = 3.0; t < m.PathEndTime(); t += 0.01) {
    min_to_wp1 = std::min(min_to_wp1, (m.PoseAt(t).translation() - Eigen::Vector2d(10, 1)).norm());
  }
  EXPECT_GT(min_to_wp1, 4.0);  // went straight to waypoint 3
  EXPECT_NEAR(m.PoseAt(m.PathEndTime()).x(), 1.0, 1e-9);
  EXPECT_NEAR(m.PoseAt(m.PathEndTime()).y(), 10.0, 1e-9);
}

}  // namespace
}  // namespace locstudio
