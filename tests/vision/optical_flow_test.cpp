// OpticalFlowDirection (engine/vision/optical_flow.h), Algorithm 1 of the
// VACF paper: every branch of ClassifyFlow with its boundaries, the
// direction of synthetic flow fields (a textured image shifted, zoomed or
// kept), and the forward speed from a zoom pair of known depth and motion.
#include "engine/vision/optical_flow.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace locstudio {
namespace {

constexpr Timestamp kFrame = 33'333'333;  // 30 Hz

CameraInfo Camera() { return CameraInfo{}; }  // 640 x 480, fx 525, cx 319.5

// Blobs of every size: smoothed noise at three scales, grey, 640 x 480.
cv::Mat Texture(std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat sum = cv::Mat::zeros(480, 640, CV_32F);
  for (const int cell : {4, 12, 40}) {
    cv::Mat coarse(480 / cell + 2, 640 / cell + 2, CV_32F), fine;
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::resize(coarse, fine, cv::Size(640 + 2 * cell, 480 + 2 * cell), 0, 0, cv::INTER_CUBIC);
    sum += fine(cv::Rect(cell, cell, 640, 480));
  }
  cv::Mat out;
  sum.convertTo(out, CV_8U, 255.0 / 3.0);
  return out;
}

// `image` moved as the principal point's zoom by `scale`, then shifted by dx.
cv::Mat Warp(const cv::Mat& image, double scale, double dx) {
  const CameraInfo c = Camera();
  const cv::Mat m = (cv::Mat_<double>(2, 3) << scale, 0, c.cx * (1 - scale) + dx, 0, scale, c.cy * (1 - scale));
  cv::Mat out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}

Image ToImage(const cv::Mat& grey) {
  Image image;
  image.width = grey.cols;
  image.height = grey.rows;
  image.channels = grey.channels();
  image.type = PixelType::kU8;
  image.data.assign(grey.data, grey.data + grey.total() * grey.elemSize());
  return image;
}

Image FlatDepth(double z_m) {
  Image depth;
  depth.width = 640;
  depth.height = 480;
  depth.channels = 1;
  depth.type = PixelType::kF32;
  depth.data.resize(640 * 480 * 4);
  const auto z = static_cast<float>(z_m);
  for (std::size_t i = 0; i < 640 * 480; ++i) std::memcpy(depth.data.data() + 4 * i, &z, 4);
  return depth;
}

OpticalFlowValue Flow(const cv::Mat& a, const cv::Mat& b, const Image* depth = nullptr) {
  OpticalFlowDirection flow(OpticalFlowConfig{}, Camera());
  Expected<OpticalFlowValue> first = flow.Process(0, ToImage(a), nullptr);
  EXPECT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_FALSE(first->valid) << "no previous image on the first frame";
  Expected<OpticalFlowValue> second = flow.Process(kFrame, ToImage(b), depth);
  EXPECT_TRUE(second.ok()) << second.status().ToString();
  EXPECT_TRUE(second->valid);
  return *second;
}

TEST(ClassifyFlowTest, EveryBranchOfAlgorithmOneWithStrictThresholds) {
  const double t = 0.5;
  EXPECT_EQ(ClassifyFlow(1.0, 1.0, t), FlowDirection::kLeft);
  EXPECT_EQ(ClassifyFlow(-1.0, -1.0, t), FlowDirection::kRight);
  EXPECT_EQ(ClassifyFlow(-1.0, 1.0, t), FlowDirection::kForward);
  EXPECT_EQ(ClassifyFlow(1.0, -1.0, t), FlowDirection::kBack);
  EXPECT_EQ(ClassifyFlow(0.0, 0.0, t), FlowDirection::kStop);
  // = T is not > T: each branch falls through to stop at its boundary.
  EXPECT_EQ(ClassifyFlow(0.5, 1.0, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(1.0, 0.5, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(-0.5, -1.0, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(-1.0, -0.5, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(-0.5, 1.0, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(-1.0, 0.5, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(0.5, -1.0, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(1.0, -0.5, t), FlowDirection::kStop);
  // Just beyond the boundary each branch fires.
  EXPECT_EQ(ClassifyFlow(0.5001, 0.5001, t), FlowDirection::kLeft);
  EXPECT_EQ(ClassifyFlow(-0.5001, 0.5001, t), FlowDirection::kForward);
  // One side moving, the other still: stop.
  EXPECT_EQ(ClassifyFlow(3.0, 0.0, t), FlowDirection::kStop);
  EXPECT_EQ(ClassifyFlow(0.0, -3.0, t), FlowDirection::kStop);
  EXPECT_STREQ(FlowDirectionName(FlowDirection::kForward), "forward");
  EXPECT_STREQ(FlowDirectionName(FlowDirection::kBack), "back");
}

TEST(OpticalFlowTest, ImageMovingRightOnBothSidesIsATurnLeft) {
  const cv::Mat a = Texture(1);
  const OpticalFlowValue f = Flow(a, Warp(a, 1.0, 3.0));
  EXPECT_EQ(f.direction, FlowDirection::kLeft) << f.avg_vx_left_px << " " << f.avg_vx_right_px;
  EXPECT_NEAR(f.avg_vx_left_px, 3.0, 0.2);
  EXPECT_NEAR(f.avg_vx_right_px, 3.0, 0.2);
  EXPECT_GE(f.tracks_left, 50);
  EXPECT_GE(f.tracks_right, 50);
  // du = 3 px at the image's middle is a turn of about 3 / fx / dt rad/s to the left.
  EXPECT_GT(f.yaw_rate_rps, 0.0);
  EXPECT_NEAR(f.yaw_rate_rps, 3.0 / 525.0 * 30.0, 0.03);
  EXPECT_TRUE(std::isnan(f.velocity_mps)) << "no depth, no speed";
}

TEST(OpticalFlowTest, ImageMovingLeftOnBothSidesIsATurnRight) {
  const cv::Mat a = Texture(2);
  const OpticalFlowValue f = Flow(a, Warp(a, 1.0, -3.0));
  EXPECT_EQ(f.direction, FlowDirection::kRight) << f.avg_vx_left_px << " " << f.avg_vx_right_px;
  EXPECT_LT(f.yaw_rate_rps, 0.0);
}

TEST(OpticalFlowTest, ExpansionIsForwardAndContractionIsBack) {
  const cv::Mat a = Texture(3);
  const OpticalFlowValue in = Flow(a, Warp(a, 1.03, 0.0));
  EXPECT_EQ(in.direction, FlowDirection::kForward) << in.avg_vx_left_px << " " << in.avg_vx_right_px;
  EXPECT_LT(in.avg_vx_left_px, -1.0);
  EXPECT_GT(in.avg_vx_right_px, 1.0);
  const OpticalFlowValue out = Flow(a, Warp(a, 1.0 / 1.03, 0.0));
  EXPECT_EQ(out.direction, FlowDirection::kBack) << out.avg_vx_left_px << " " << out.avg_vx_right_px;
}

TEST(OpticalFlowTest, SameImageIsStop) {
  const cv::Mat a = Texture(4);
  const OpticalFlowValue f = Flow(a, a.clone(), nullptr);
  EXPECT_EQ(f.direction, FlowDirection::kStop);
  EXPECT_NEAR(f.avg_vx_left_px, 0.0, 0.05);
  EXPECT_NEAR(f.avg_vx_right_px, 0.0, 0.05);
}

TEST(OpticalFlowTest, TexturelessImageIsStopNotADirection) {
  const cv::Mat flat(480, 640, CV_8U, cv::Scalar(128));
  const OpticalFlowValue f = Flow(flat, flat.clone());
  EXPECT_EQ(f.direction, FlowDirection::kStop);
  EXPECT_EQ(f.tracks_left + f.tracks_right, 0);
}

// A wall facing the camera at Z = 4 m, the camera 1 m/s towards it for one
// 30 Hz frame: the image zooms by Z / (Z - V dt); the depth of the second
// frame is Z - V dt. Step 5 must give back V.
TEST(OpticalFlowTest, SpeedFromAZoomPairWithKnownDepthIsTheTrueSpeed) {
  const double z = 4.0, v = 1.0, dt = StampToSeconds(kFrame);
  const double z_now = z - v * dt;
  const cv::Mat a = Texture(5);
  const Image depth = FlatDepth(z_now);
  const OpticalFlowValue f = Flow(a, Warp(a, z / z_now, 0.0), &depth);
  EXPECT_NEAR(f.velocity_mps, v, 0.05 * v);
  // Backwards at 0.5 m/s.
  const double z_back = z + 0.5 * dt;
  const Image depth_back = FlatDepth(z_back);
  const OpticalFlowValue b = Flow(a, Warp(a, z / z_back, 0.0), &depth_back);
  EXPECT_NEAR(b.velocity_mps, -0.5, 0.05 * 0.5);
}

TEST(OpticalFlowTest, RawDepthUsesTheCameraDepthScale) {
  const double z = 3.0, v = 0.8, dt = StampToSeconds(kFrame);
  const double z_now = z - v * dt;
  Image depth = FlatDepth(0.0);
  depth.type = PixelType::kU16;
  depth.data.assign(640 * 480 * 2, 0);
  const auto raw = static_cast<std::uint16_t>(std::lround(z_now * Camera().depth_scale));
  for (std::size_t i = 0; i < 640 * 480; ++i) std::memcpy(depth.data.data() + 2 * i, &raw, 2);
  const cv::Mat a = Texture(6);
  const OpticalFlowValue f = Flow(a, Warp(a, z / z_now, 0.0), &depth);
  EXPECT_NEAR(f.velocity_mps, v, 0.05 * v);
}

TEST(OpticalFlowTest, ColourFramesWorkAndBadImagesAreErrors) {
  cv::Mat colour;
  cv::cvtColor(Texture(7), colour, cv::COLOR_GRAY2RGB);
  OpticalFlowDirection flow(OpticalFlowConfig{}, Camera());
  ASSERT_TRUE(flow.Process(0, ToImage(colour), nullptr).ok());
  Expected<OpticalFlowValue> f = flow.Process(kFrame, ToImage(Warp(colour, 1.0, 2.0)), nullptr);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_EQ(f->direction, FlowDirection::kLeft);
  Image bad = ToImage(colour);
  bad.type = PixelType::kF32;
  EXPECT_FALSE(flow.Process(2 * kFrame, bad, nullptr).ok());
  Image small_depth = FlatDepth(2.0);
  small_depth.width = 320;
  EXPECT_FALSE(flow.Process(2 * kFrame, ToImage(colour), &small_depth).ok());
  flow.Reset();
  Expected<OpticalFlowValue> after = flow.Process(3 * kFrame, ToImage(colour), nullptr);
  ASSERT_TRUE(after.ok());
  EXPECT_FALSE(after->valid) << "Reset forgets the previous image";
}

TEST(OpticalFlowConfigTest, FieldsAndValidation) {
  OpticalFlowConfig c;
  EXPECT_TRUE(ValidateConfig(c, "optical_flow").ok());
  c.window_px = 20;
  const Status even = ValidateConfig(c, "optical_flow");
  EXPECT_FALSE(even.ok());
  EXPECT_NE(even.message().find("window"), std::string::npos) << even.message();
  OpticalFlowConfig d;
  ConfigView view = Bind("optical_flow", d);
  EXPECT_TRUE(view.SetFromText("threshold", "1.5").ok());
  EXPECT_DOUBLE_EQ(d.threshold_px, 1.5);
  EXPECT_FALSE(view.SetFromText("side_fraction", "0.9").ok());
}

}  // namespace
}  // namespace locstudio
