#include "engine/mcl/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

struct Moments {
  double mean = 0, var = 0;
};

template <typename F>
Moments Measure(int n, F sample) {
  double s = 0, ss = 0;
  for (int i = 0; i < n; ++i) {
    const double v = sample();
    s += v;
    ss += v * v;
  }
  Moments m;
  m.mean = s / n;
  m.var = (ss - n * m.mean * m.mean) / (n - 1);
  return m;
}

// Checks a sample mean (within 4 standard errors) and variance (within 5%).
void ExpectMoments(const Moments& m, double mean, double var, int n, const char* what) {
  EXPECT_NEAR(m.mean, mean, 4.0 * std::sqrt(var / n)) << what;
  EXPECT_NEAR(m.var, var, 0.05 * var) << what;
}

TEST(MotionModelTest, DifferentialSamplesMatchTheAlphaVariances) {
  OdomMotionConfig c;
  c.alpha1 = 0.1;
  c.alpha2 = 0.05;
  c.alpha3 = 0.02;  // keeps trans_hat > 0 (6 sigma), so the bearing is rot1_hat
  c.alpha4 = 0.02;
  const OdomMotionModel model(c);
  // rot1 = 0.3, trans = 1.0, rot2 = 0.2 (Probabilistic Robotics Table 5.6).
  const double rot1 = 0.3, trans = 1.0, rot2 = 0.2;
  const Pose2 motion(trans * std::cos(rot1), trans * std::sin(rot1), rot1 + rot2);
  const Pose2 start(2.0, -1.0, 0.7);
  const int n = 10000;
  Rng rng(11);
  std::vector<Pose2> out;
  for (int i = 0; i < n; ++i) out.push_back(model.Sample(start, motion, rng));
  std::size_t k = 0;
  // In the start frame, the end point is trans_hat at bearing rot1_hat, and
  // the final heading is rot1_hat + rot2_hat.
  auto local = [&](const Pose2& p) { return start.Inverse() * p; };
  k = 0;
  const Moments d = Measure(n, [&] { return local(out[k++]).translation().norm(); });
  k = 0;
  const Moments b = Measure(n, [&] {
    const Pose2 l = local(out[k++]);
    return std::atan2(l.y(), l.x());
  });
  k = 0;
  const Moments r2 = Measure(n, [&] {
    const Pose2 l = local(out[k++]);
    return AngleDiff(l.yaw(), std::atan2(l.y(), l.x()));
  });
  ExpectMoments(d, trans, c.alpha3 * trans * trans + c.alpha4 * (rot1 * rot1 + rot2 * rot2), n, "trans");
  ExpectMoments(b, rot1, c.alpha1 * rot1 * rot1 + c.alpha2 * trans * trans, n, "rot1");
  ExpectMoments(r2, rot2, c.alpha1 * rot2 * rot2 + c.alpha2 * trans * trans, n, "rot2");
}

TEST(MotionModelTest, DifferentialBackwardDrivingUsesTheDistanceToPi) {
  OdomMotionConfig c;
  c.alpha1 = 0.1;
  c.alpha2 = 0.0;
  c.alpha3 = 0.0;
  c.alpha4 = 0.0;
  const OdomMotionModel model(c);
  // Straight backwards: rot1 = pi, rot2 = -pi, both "no turn" for the noise.
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const Pose2 p = model.Sample(Pose2(), Pose2(-0.5, 0.0, 0.0), rng);
    EXPECT_NEAR(p.x(), -0.5, 1e-12);
    EXPECT_NEAR(p.y(), 0.0, 1e-12);
    EXPECT_NEAR(p.yaw(), 0.0, 1e-12);
  }
}

TEST(MotionModelTest, OmniSamplesMatchTheAlphaVariances) {
  OdomMotionConfig c;
  c.robot_model_type = RobotModelType::kOmnidirectional;
  c.alpha1 = 0.1;
  c.alpha2 = 0.05;
  c.alpha3 = 0.08;
  c.alpha4 = 0.2;
  c.alpha5 = 0.03;
  const OdomMotionModel model(c);
  const double bearing = 1.2, trans = 0.8, rot = 0.5;  // sideways-ish travel while turning
  const Pose2 motion(trans * std::cos(bearing), trans * std::sin(bearing), rot);
  const int n = 10000;
  Rng rng(12);
  std::vector<Pose2> out;
  for (int i = 0; i < n; ++i) out.push_back(model.Sample(Pose2(), motion, rng));
  std::size_t k = 0;
  const Eigen::Vector2d along(std::cos(bearing), std::sin(bearing)), left(-std::sin(bearing), std::cos(bearing));
  const Moments t = Measure(n, [&] { return out[k++].translation().dot(along); });
  k = 0;
  const Moments s = Measure(n, [&] { return -out[k++].translation().dot(left); });  // nav2: strafe to the right
  k = 0;
  const Moments r = Measure(n, [&] { return out[k++].yaw(); });
  ExpectMoments(t, trans, c.alpha3 * trans * trans + c.alpha1 * rot * rot, n, "trans");
  ExpectMoments(s, 0.0, c.alpha1 * rot * rot + c.alpha5 * trans * trans, n, "strafe");
  ExpectMoments(r, rot, c.alpha4 * rot * rot + c.alpha2 * trans * trans, n, "rot");
}

TEST(MotionModelTest, ZeroNoiseReproducesTheOdometry) {
  OdomMotionConfig c;
  c.alpha1 = c.alpha2 = c.alpha3 = c.alpha4 = c.alpha5 = 0.0;
  Rng rng(1);
  const Pose2 start(1, 2, 3), motion(0.3, -0.1, 0.4);
  for (const RobotModelType type : {RobotModelType::kDifferential, RobotModelType::kOmnidirectional}) {
    c.robot_model_type = type;
    const Pose2 p = OdomMotionModel(c).Sample(start, motion, rng);
    const Pose2 want = start * motion;
    EXPECT_NEAR(p.x(), want.x(), 1e-12) << static_cast<int>(type);
    EXPECT_NEAR(p.y(), want.y(), 1e-12) << static_cast<int>(type);
    EXPECT_NEAR(AngleDiff(p.yaw(), want.yaw()), 0.0, 1e-12) << static_cast<int>(type);
  }
}

}  // namespace
}  // namespace locstudio
