// OpticalFlowDirection (engine/vision/optical_flow.h, VACF Algorithm 1) on
// the simulator's camera frames (OSMesa, colour noise on): a robot driving
// ahead, backing up and turning on the spot in a corridor with posters
// gives the direction of its motion, the forward speed from the depth and
// the yaw rate (both at once when it drives along an arc).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/world.h"
#include "engine/vision/optical_flow.h"

namespace locstudio {
namespace {

constexpr Timestamp kFrame = 33'333'333;  // 30 Hz

World Corridor() {
  std::vector<WallSegment> walls = {
      {{0, 0}, {40, 0}, ""}, {{40, 0}, {40, 3}, ""}, {{40, 3}, {0, 3}, ""}, {{0, 3}, {0, 0}, ""}};
  return World::FromWalls(walls, {}, "textured", 0.05, 1.0, {{1, 1.5}}).value();
}

struct Drive {
  int frames = 0, matching = 0;
  std::vector<double> speeds, yaw_rates;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

class FlowSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = OffscreenContext::Create(1, 1);
    ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
    ctx_ = std::move(*ctx);
    ASSERT_TRUE(ctx_->MakeCurrent().ok());
    auto cam = CameraSim::Create(settings_, world_, "textured", 7, 8, OffscreenContext::GetProcFn());
    ASSERT_TRUE(cam.ok()) << cam.status().ToString();
    cam_ = std::move(*cam);
  }

  // 30 frames from `start`, moving at v (m/s) and turning at w (rad/s).
  Drive Run(const Pose2& start, double v, double w, FlowDirection expected) {
    OpticalFlowDirection flow(OpticalFlowConfig{}, MakeCameraInfo(settings_));
    Drive d;
    for (int i = 0; i < 30; ++i) {
      const double t = StampToSeconds(i * kFrame);
      // Along the arc: the base moves the way it faces.
      const double yaw = start.yaw() + w * t;
      const double dx = w == 0.0 ? v * t * std::cos(yaw) : v / w * (std::sin(yaw) - std::sin(start.yaw()));
      const double dy = w == 0.0 ? v * t * std::sin(yaw) : v / w * (std::cos(start.yaw()) - std::cos(yaw));
      const Pose2 pose(start.x() + dx, start.y() + dy, yaw);
      Expected<RgbdFrame> frame = cam_->Capture(i * kFrame, pose, {});
      EXPECT_TRUE(frame.ok());
      if (!frame.ok()) return d;
      Expected<OpticalFlowValue> f = flow.Process(i * kFrame, **frame->Rgb(), frame->Depth()->get());
      EXPECT_TRUE(f.ok()) << f.status().ToString();
      if (!f.ok() || !f->valid) continue;
      ++d.frames;
      d.matching += f->direction == expected ? 1 : 0;
      if (std::isfinite(f->velocity_mps)) d.speeds.push_back(f->velocity_mps);
      d.yaw_rates.push_back(f->yaw_rate_rps);
    }
    std::printf("v %.2f m/s, w %.2f rad/s: %d of %d frames %s, median v %.3f m/s, median yaw rate %.3f rad/s\n", v, w,
                d.matching, d.frames, FlowDirectionName(expected), Median(d.speeds), Median(d.yaw_rates));
    return d;
  }

  World world_ = Corridor();
  CameraSettings settings_;  // 640 x 480, fx 525, 1 m high, 0.1 m ahead of the base
  std::unique_ptr<OffscreenContext> ctx_;
  std::unique_ptr<CameraSim> cam_;
};

TEST_F(FlowSimTest, DrivingAheadIsForwardAtTheDrivenSpeed) {
  const Drive d = Run(Pose2(2.0, 1.5, 0.0), 1.0, 0.0, FlowDirection::kForward);
  EXPECT_EQ(d.frames, 29);
  EXPECT_GE(d.matching, 27) << "of " << d.frames;
  EXPECT_NEAR(Median(d.speeds), 1.0, 0.1);
  EXPECT_NEAR(Median(d.yaw_rates), 0.0, 0.05);
}

TEST_F(FlowSimTest, BackingUpIsBackAtTheDrivenSpeed) {
  const Drive d = Run(Pose2(6.0, 1.5, 0.0), -0.6, 0.0, FlowDirection::kBack);
  EXPECT_GE(d.matching, 27) << "of " << d.frames;
  EXPECT_NEAR(Median(d.speeds), -0.6, 0.08);
}

TEST_F(FlowSimTest, TurningOnTheSpotIsLeftOrRightAtTheTurnRate) {
  const Drive left = Run(Pose2(5.0, 1.5, 0.0), 0.0, 0.5, FlowDirection::kLeft);
  EXPECT_GE(left.matching, 27) << "of " << left.frames;
  EXPECT_NEAR(Median(left.yaw_rates), 0.5, 0.05);
  const Drive right = Run(Pose2(5.0, 1.5, 0.0), 0.0, -0.5, FlowDirection::kRight);
  EXPECT_GE(right.matching, 27) << "of " << right.frames;
  EXPECT_NEAR(Median(right.yaw_rates), -0.5, 0.05);
  EXPECT_NEAR(Median(left.speeds), 0.0, 0.05) << "a turn is not an advance";
  EXPECT_NEAR(Median(right.speeds), 0.0, 0.05);
}

TEST_F(FlowSimTest, DrivingWhileTurningGivesBothTheSpeedAndTheTurnRate) {
  // Algorithm 1 calls it a left turn: the turn's flow outweighs the
  // advance's on the left side too.
  const Drive d = Run(Pose2(2.0, 1.2, 0.1), 0.8, 0.25, FlowDirection::kLeft);
  EXPECT_GE(d.matching, 20) << "of " << d.frames;
  EXPECT_NEAR(Median(d.speeds), 0.8, 0.1);
  EXPECT_NEAR(Median(d.yaw_rates), 0.25, 0.05);
}

TEST_F(FlowSimTest, StandingStillIsStop) {
  const Drive d = Run(Pose2(5.0, 1.5, 0.3), 0.0, 0.0, FlowDirection::kStop);
  EXPECT_EQ(d.matching, d.frames);
  EXPECT_NEAR(Median(d.speeds), 0.0, 0.02);
}

}  // namespace
}  // namespace locstudio
