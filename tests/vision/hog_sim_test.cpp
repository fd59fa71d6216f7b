// HogPeopleDetector (engine/vision/people_detector.h) on the simulator's
// camera frames (engine/sim/camera_sim.h, OSMesa): people walking 2-8 m in
// front of the camera in a textured corridor must look enough like people
// for the HOG detector, and the bare corridor must not.
//
// A detection finds the person when its inner person box (the centre 50 %
// of the width and 75 % of the height of the 64 x 128 window, as in
// hog_vtest_test.cpp) and the person's projected box (the 1.7 m x 0.5 m
// upright rectangle at the person's distance) have IoU >= 0.4 (the
// projected box is wider than a walking body seen from the front).
// LOCSTUDIO_HOG_SIM_DUMP=<folder> writes the frames as PNG with the boxes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/rng.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/world.h"
#include "engine/vision/people_detector.h"

namespace locstudio {
namespace {

constexpr double kCorridorWidthM = 3.0;

World Corridor() {
  std::vector<WallSegment> walls = {{{0, 0}, {40, 0}, ""},
                                    {{40, 0}, {40, kCorridorWidthM}, ""},
                                    {{40, kCorridorWidthM}, {0, kCorridorWidthM}, ""},
                                    {{0, kCorridorWidthM}, {0, 0}, ""}};
  return World::FromWalls(walls, {}, "textured", 0.05, 1.0, {{1, 1.5}}).value();
}

double Iou(const PersonBox& a, const PersonBox& b) {
  const double ix = std::max(0.0f, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const double iy = std::max(0.0f, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const double inter = ix * iy;
  return inter / (static_cast<double>(a.w * a.h + b.w * b.h) - inter);
}

PersonBox InnerBox(const PersonBox& d) { return {d.x + 0.25f * d.w, d.y + 0.125f * d.h, 0.5f * d.w, 0.75f * d.h, 0}; }

// The person's upright rectangle seen by the camera looking along +x from
// (camera_x, camera_y) at camera_z.
PersonBox Projected(const CameraInfo& k, const CameraSettings& s, double camera_x, double camera_y,
                    const CameraPerson& p) {
  const double z = p.position.x() - camera_x, lateral = p.position.y() - camera_y;
  const double u = k.cx - k.fx * lateral / z, half_w = k.fx * p.radius_m / z;
  const double top = k.cy + k.fy * (s.height_m - p.height_m) / z, bottom = k.cy + k.fy * s.height_m / z;
  return {static_cast<float>(u - half_w), static_cast<float>(top), static_cast<float>(2 * half_w),
          static_cast<float>(bottom - top), 0};
}

void Dump(const std::string& path, const Image& rgb, const std::vector<PersonBox>& found, const PersonBox* truth) {
  cv::Mat m(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data())), bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  auto rect = [](const PersonBox& b) {
    return cv::Rect(static_cast<int>(b.x), static_cast<int>(b.y), static_cast<int>(b.w), static_cast<int>(b.h));
  };
  for (const PersonBox& b : found) cv::rectangle(bgr, rect(InnerBox(b)), {0, 255, 0}, 2);
  if (truth != nullptr) cv::rectangle(bgr, rect(*truth), {0, 0, 255}, 1);
  cv::imwrite(path, bgr);
}

class HogSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = OffscreenContext::Create(1, 1);
    ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
    ctx_ = std::move(*ctx);
    ASSERT_TRUE(ctx_->MakeCurrent().ok());
  }
  std::unique_ptr<OffscreenContext> ctx_;
};

TEST_F(HogSimTest, WalkingPeopleTwoToSixMetresAwayAreFoundAndTheEmptyCorridorIsNot) {
  const World world = Corridor();
  CameraSettings settings;  // 640 x 480, fx 525, 1 m high, colour noise 2 levels
  auto cam = CameraSim::Create(settings, world, "textured", 7, 8, OffscreenContext::GetProcFn());
  ASSERT_TRUE(cam.ok()) << cam.status().ToString();
  const CameraInfo info = MakeCameraInfo(settings);
  const HogPeopleDetector hog(HogPeopleConfig{});
  const char* dump = std::getenv("LOCSTUDIO_HOG_SIM_DUMP");
  Rng rng(3);
  const Pose2 robot(1.0, 1.5, 0.0);
  const double camera_x = 1.0 + settings.x_m, camera_y = 1.5;
  const int frames = 60;  // 2-8 m, 10 a metre
  int found = 0, tried = 0, false_positives = 0, empty_false_positives = 0;
  std::vector<int> found_by_metre(8, 0), tried_by_metre(8, 0);
  for (int i = 0; i < frames; ++i) {
    CameraPerson person;
    const double distance = 2.0 + 6.0 * (i + 0.5) / frames;
    person.position = {camera_x + distance, camera_y + rng.Uniform(-0.6, 0.6)};
    person.id = i;
    person.heading_rad = rng.Uniform(-M_PI, M_PI);  // towards, away, across
    person.walk_phase_rad = rng.Uniform(0.0, 2.0 * M_PI);
    Expected<RgbdFrame> frame = (*cam)->Capture(i, robot, {person});
    ASSERT_TRUE(frame.ok()) << frame.status().ToString();
    const Image& rgb = *frame->Rgb().value();
    Expected<std::vector<PersonBox>> boxes = hog.Detect(rgb);
    ASSERT_TRUE(boxes.ok()) << boxes.status().ToString();
    const PersonBox truth = Projected(info, settings, camera_x, camera_y, person);
    bool hit = false;
    for (const PersonBox& b : *boxes) {
      if (!hit && Iou(InnerBox(b), truth) >= 0.4) {
        hit = true;
      } else {
        ++false_positives;
      }
    }
    if (distance <= 6.0) {
      ++tried;
      found += hit ? 1 : 0;
    }
    const auto metre = static_cast<std::size_t>(distance);
    ++tried_by_metre[metre];
    found_by_metre[metre] += hit ? 1 : 0;
    if (dump != nullptr) Dump(std::string(dump) + "/person_" + std::to_string(i) + ".png", rgb, *boxes, &truth);
    // The same corridor, the person gone.
    Expected<RgbdFrame> empty = (*cam)->Capture(i, Pose2(1.0 + 0.3 * i, 1.5 + rng.Uniform(-0.5, 0.5), 0.0), {});
    ASSERT_TRUE(empty.ok());
    Expected<std::vector<PersonBox>> none = hog.Detect(*empty->Rgb().value());
    ASSERT_TRUE(none.ok());
    empty_false_positives += static_cast<int>(none->size());
  }
  const double recall = static_cast<double>(found) / tried;
  std::printf(
      "simulated frames, HOG defaults: recall %.3f (%d of %d people 2-6 m), %d false positives beside "
      "them (2-8 m), %d in %d empty frames\n",
      recall, found, tried, false_positives, empty_false_positives, frames);
  for (std::size_t m = 2; m < 8; ++m) {
    if (tried_by_metre[m] > 0) std::printf("  %zu-%zu m: %d of %d\n", m, m + 1, found_by_metre[m], tried_by_metre[m]);
  }
  // Measured: 39 of 40 (0.975) at 2-6 m, 56 of 60 at 2-8 m; 1 false positive beside the people, none in the
  // empty corridor.
  EXPECT_GE(recall, 0.9);
  EXPECT_LE(false_positives, 4);
  EXPECT_LE(empty_false_positives, 3);
}

}  // namespace
}  // namespace locstudio
