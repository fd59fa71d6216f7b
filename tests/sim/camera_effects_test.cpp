// The simulated camera's VO failure modes (engine/sim/camera_effects.h):
// motion blur along each pixel's image motion (its length against
// omega fx exposure, against the projection of a moved camera, none when
// still), and no depth on grazing and on dark surfaces.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_effects.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/world.h"

namespace locstudio {
namespace {

using sim_internal::ApplyMotionBlur;
using sim_internal::CameraTwist;
using sim_internal::InvalidateDepth;
using sim_internal::PixelMotion;
using sim_internal::TwistOfCamera;

Image Rgb8(int w, int h, std::uint8_t value) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = 3;
  im.type = PixelType::kU8;
  im.data.assign(static_cast<std::size_t>(w) * h * 3, value);
  return im;
}

Image DepthF32(int w, int h, float z) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = 1;
  im.type = PixelType::kF32;
  im.data.resize(static_cast<std::size_t>(w) * h * 4);
  auto* p = reinterpret_cast<float*>(im.data.data());
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i) p[i] = z;
  return im;
}

float DepthAt(const Image& depth, int u, int v) {
  float z = 0.0f;
  std::memcpy(&z, depth.data.data() + (static_cast<std::size_t>(v) * depth.width + u) * 4, 4);
  return z;
}

std::uint8_t Red(const Image& rgb, int u, int v) { return rgb.data[(static_cast<std::size_t>(v) * rgb.width + u) * 3]; }

// Width of a blurred step edge in row v: the step over the steepest 1-pixel
// rise (a box blur of length L turns the step into a ramp of slope step / L).
double EdgeWidth(const Image& rgb, int v) {
  const double step = Red(rgb, rgb.width - 1, v) - Red(rgb, 0, v);
  double steepest = 0.0;
  for (int u = 1; u < rgb.width; ++u) steepest = std::max(steepest, double(Red(rgb, u, v)) - Red(rgb, u - 1, v));
  return step / steepest;
}

TEST(CameraEffectsTest, YawBlursAVerticalEdgeOverOmegaTimesFxTimesExposure) {
  CameraInfo k;  // 640 x 480, fx 525, centre 319.5
  const Pose3 mount = CameraMount(CameraSettings{});
  const double exposure = 0.015;
  for (const double omega : {0.5, 1.0, 2.0}) {
    Image rgb = Rgb8(640, 480, 40);
    for (int v = 0; v < 480; ++v) {
      for (int u = 320; u < 640; ++u) {
        for (int c = 0; c < 3; ++c) rgb.data[(static_cast<std::size_t>(v) * 640 + u) * 3 + c] = 220;
      }
    }
    const Image depth = DepthF32(640, 480, 3.0f);
    ApplyMotionBlur(k, TwistOfCamera(mount, 0.0, omega), exposure, depth, &rgb);
    const double expected = omega * k.fx * exposure;  // 3.9, 7.9, 15.8 px (x ~ 0 at the edge)
    EXPECT_NEAR(EdgeWidth(rgb, 240), expected, 1.0) << "omega " << omega;
    EXPECT_NEAR(EdgeWidth(rgb, 20), expected, 1.0) << "omega " << omega << ", top row";
  }
}

TEST(CameraEffectsTest, PixelMotionIsTheProjectionOfTheMovedCamera) {
  CameraInfo k;
  CameraSettings s;
  s.x_m = 0.3;
  s.y_m = -0.1;
  s.yaw_rad = 0.4;
  s.pitch_rad = 0.2;
  const Pose3 mount = CameraMount(s);
  const double v = 1.3, omega = -0.9, dt = 1e-4, exposure = 0.015;
  // The base after dt on its arc.
  const Pose2 moved(v * dt * std::cos(0.5 * omega * dt), v * dt * std::sin(0.5 * omega * dt), omega * dt);
  const Pose3 cam0 = mount, cam1 = Pose3::FromPose2(moved) * mount;
  const auto project = [&](const Pose3& T_world_camera, const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d p = T_world_camera.Inverse() * p_world;
    return Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
  };
  const CameraTwist twist = TwistOfCamera(mount, v, omega);
  for (const Eigen::Vector3d& p_cam : {Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d(-0.8, 0.4, 1.5),
                                       Eigen::Vector3d(1.5, -0.6, 4.0), Eigen::Vector3d(0.2, 0.7, 0.8)}) {
    const Eigen::Vector3d p_world = cam0 * p_cam;
    const Eigen::Vector2d a = project(cam0, p_world), b = project(cam1, p_world);
    const Eigen::Vector2d expected = (b - a) * (exposure / dt);
    const Eigen::Vector2d got = PixelMotion(k, twist, a.x(), a.y(), p_cam.z(), exposure);
    EXPECT_NEAR(got.x(), expected.x(), 0.01 + 1e-3 * expected.norm()) << p_cam.transpose();
    EXPECT_NEAR(got.y(), expected.y(), 0.01 + 1e-3 * expected.norm()) << p_cam.transpose();
  }
  // Driving straight: a surface at 1 m moves four times as far as one at 4 m.
  const CameraTwist forward = TwistOfCamera(CameraMount(CameraSettings{}), 1.5, 0.0);
  const double near = PixelMotion(k, forward, 600, 240, 1.0, exposure).norm();
  const double far = PixelMotion(k, forward, 600, 240, 4.0, exposure).norm();
  EXPECT_GT(near, 2.0);
  EXPECT_NEAR(near / far, 4.0, 1e-3);
}

TEST(CameraEffectsTest, LensBlurKeepsFlatAreasAndSoftensAStepSymmetrically) {
  Image rgb = Rgb8(64, 48, 40);
  for (int v = 0; v < 48; ++v) {
    for (int u = 32; u < 64; ++u) {
      for (int c = 0; c < 3; ++c) rgb.data[(static_cast<std::size_t>(v) * 64 + u) * 3 + c] = 200;
    }
  }
  sim_internal::ApplyLensBlur(1.0, &rgb);
  EXPECT_EQ(Red(rgb, 5, 20), 40);
  EXPECT_EQ(Red(rgb, 60, 20), 200);
  // The step between columns 31 and 32: a ramp over a few pixels, symmetric about 120.
  EXPECT_GT(Red(rgb, 31, 20), 60);
  EXPECT_LT(Red(rgb, 32, 20), 180);
  EXPECT_NEAR(Red(rgb, 31, 20) + Red(rgb, 32, 20), 240, 1);
  EXPECT_NEAR(Red(rgb, 30, 20) + Red(rgb, 33, 20), 240, 1);
  EXPECT_EQ(Red(rgb, 27, 20), 40);
  for (int u = 1; u < 64; ++u) EXPECT_GE(Red(rgb, u, 20), Red(rgb, u - 1, 20));
}

TEST(CameraEffectsTest, DarkPixelsHaveNoDepth) {
  CameraInfo k;
  Image rgb = Rgb8(640, 480, 100);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 200; ++u) {
      for (int c = 0; c < 3; ++c) rgb.data[(static_cast<std::size_t>(v) * 640 + u) * 3 + c] = 15;
    }
  }
  Image depth = DepthF32(640, 480, 2.0f);
  InvalidateDepth(k, 0.0, 20.0, rgb, &depth);
  EXPECT_EQ(DepthAt(depth, 100, 240), 0.0f);
  EXPECT_EQ(DepthAt(depth, 199, 10), 0.0f);
  EXPECT_EQ(DepthAt(depth, 200, 240), 2.0f);
  EXPECT_EQ(DepthAt(depth, 600, 400), 2.0f);
  Image off = DepthF32(640, 480, 2.0f);
  InvalidateDepth(k, 0.0, 0.0, rgb, &off);
  EXPECT_EQ(DepthAt(off, 100, 240), 2.0f);
}

class CameraEffectsSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = OffscreenContext::Create(1, 1);
    ASSERT_TRUE(ctx.ok()) << ctx.status().ToString();
    ctx_ = std::move(*ctx);
    ASSERT_TRUE(ctx_->MakeCurrent().ok());
  }
  std::unique_ptr<CameraSim> MakeCamera(const CameraSettings& settings, const World& world) {
    auto cam = CameraSim::Create(settings, world, "textured", 7, 8, OffscreenContext::GetProcFn());
    EXPECT_TRUE(cam.ok()) << cam.status().ToString();
    return cam.ok() ? std::move(*cam) : nullptr;
  }
  std::unique_ptr<OffscreenContext> ctx_;
};

CameraSettings Clean() {
  CameraSettings s;
  s.x_m = 0.0;
  s.color_sigma = 0.0;
  s.depth_sigma_a_m = 0.0;
  s.depth_sigma_b_per_m = 0.0;
  return s;
}

// Sum of squared horizontal differences of the green channel in the wall rows.
double HorizontalGradientEnergy(const Image& rgb) {
  double e = 0.0;
  for (int v = 150; v < 330; ++v) {
    for (int u = 1; u < rgb.width; ++u) {
      const double d = double(rgb.data[(static_cast<std::size_t>(v) * rgb.width + u) * 3 + 1]) -
                       rgb.data[(static_cast<std::size_t>(v) * rgb.width + u - 1) * 3 + 1];
      e += d * d;
    }
  }
  return e;
}

TEST_F(CameraEffectsSimTest, BlurGrowsWithTheYawRateAndIsAbsentWhenStill) {
  const World world = World::FromWalls({{{4, -20}, {4, 20}, "textured"}, {{-2, -20}, {-2, 20}, "textured"}}, {},
                                       "textured", 0.05, 1.0, {{1, 0}})
                          .value();
  CameraSettings sharp_settings = Clean();
  auto sharp_cam = MakeCamera(sharp_settings, world);
  CameraSettings blur_settings = Clean();
  blur_settings.exposure_s = 0.015;
  auto blur_cam = MakeCamera(blur_settings, world);
  ASSERT_TRUE(sharp_cam && blur_cam);
  const Pose2 pose(1.0, 0.0, 0.0);  // the textured wall 3 m ahead
  const RgbdFrame sharp = sharp_cam->Capture(0, pose, {}, {1.0, 1.0}).value();
  const RgbdFrame still = blur_cam->Capture(0, pose, {}, {0.0, 0.0}).value();
  EXPECT_EQ((*sharp.Rgb())->data, (*still.Rgb())->data) << "no motion, no blur";
  double previous = HorizontalGradientEnergy(**sharp.Rgb());
  const double unblurred = previous;
  for (const double omega : {0.3, 0.8, 1.5, 3.0}) {
    const RgbdFrame f = blur_cam->Capture(0, pose, {}, {0.0, omega}).value();
    const double e = HorizontalGradientEnergy(**f.Rgb());
    EXPECT_LT(e, 0.9 * previous) << "omega " << omega;
    previous = e;
    EXPECT_EQ((*f.Depth())->data, (*still.Depth())->data) << "depth is not blurred";
  }
  EXPECT_LT(previous, 0.25 * unblurred);
}

TEST_F(CameraEffectsSimTest, GrazingWallPixelsHaveNoDepthAndHeadOnOnesDo) {
  // A wall 1 m to the left along the view: pixel x = (u - cx) / fx on the
  // horizon row sees it at z = 1 / |x|, at acos(|x| / sqrt(1 + x^2)) from its normal.
  const World side = World::FromWalls({{{-20, 1}, {40, 1}, "plain"}}, {}, "plain", 0.05, 1.0, {{0, 0}}).value();
  CameraSettings s = Clean();
  s.max_incidence_deg = 75.0;
  auto cam = MakeCamera(s, side);
  ASSERT_NE(cam, nullptr);
  const Image depth = **cam->Capture(0, Pose2(0.0, 0.0, 0.0), {}).value().Depth();
  const CameraInfo k = MakeCameraInfo(s);
  int valid = 0, invalid = 0;
  for (int u = 0; u < 320; ++u) {
    const double x = (u - k.cx) / k.fx;
    if (1.0 / -x > s.max_depth_m - 0.2) continue;  // beyond max_depth anyway
    const double incidence = std::acos(-x / std::sqrt(1.0 + x * x)) * 180.0 / M_PI;
    const auto* raw = reinterpret_cast<const std::uint16_t*>(depth.data.data());
    const std::uint16_t d = raw[240 * 640 + u];
    if (incidence < 74.0) {
      EXPECT_NEAR(d / 5000.0, 1.0 / -x, 0.01 * (1.0 / -x)) << "u " << u << " at " << incidence << " deg";
      ++valid;
    } else if (incidence > 76.0) {
      EXPECT_EQ(d, 0) << "u " << u << " at " << incidence << " deg";
      ++invalid;
    }
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(invalid, 50);

  // Head-on at 3 m: every wall pixel has depth.
  const World ahead = World::FromWalls({{{4, -20}, {4, 20}, "plain"}}, {}, "plain", 0.05, 1.0, {{1, 0}}).value();
  auto cam2 = MakeCamera(s, ahead);
  ASSERT_NE(cam2, nullptr);
  const Image d2 = **cam2->Capture(0, Pose2(1.0, 0.0, 0.0), {}).value().Depth();
  const auto* raw2 = reinterpret_cast<const std::uint16_t*>(d2.data.data());
  for (int v = 100; v < 380; ++v) {
    for (int u = 0; u < 640; ++u) ASSERT_NEAR(raw2[v * 640 + u] / 5000.0, 3.0, 1e-3) << u << ", " << v;
  }
}

TEST_F(CameraEffectsSimTest, DarkSurfacesHaveNoDepth) {
  // The plain wall's intensity is about 186 of 255, the floor's (bottom
  // rows) lower: each pixel's depth is 0 exactly where the clean colour's
  // luma is below the level.
  const World ahead = World::FromWalls({{{4, -20}, {4, 20}, "plain"}}, {}, "plain", 0.05, 1.0, {{1, 0}}).value();
  CameraSettings clean_settings = Clean();
  auto clean_cam = MakeCamera(clean_settings, ahead);
  ASSERT_NE(clean_cam, nullptr);
  const RgbdFrame clean = clean_cam->Capture(0, Pose2(1.0, 0.0, 0.0), {}).value();
  const Image& rgb = **clean.Rgb();
  for (const double level : {60.0, 150.0, 200.0}) {
    CameraSettings s = Clean();
    s.dark_level = level;
    auto cam = MakeCamera(s, ahead);
    ASSERT_NE(cam, nullptr);
    const Image depth = **cam->Capture(0, Pose2(1.0, 0.0, 0.0), {}).value().Depth();
    const auto* raw = reinterpret_cast<const std::uint16_t*>(depth.data.data());
    int dark = 0, lit = 0;
    for (std::size_t i = 0; i < 640u * 480u; i += 7) {
      const double luma = 0.299 * rgb.data[i * 3] + 0.587 * rgb.data[i * 3 + 1] + 0.114 * rgb.data[i * 3 + 2];
      if (std::fabs(luma - level) < 0.01) continue;
      ASSERT_EQ(raw[i] == 0, luma < level) << "pixel " << i << " luma " << luma << " level " << level;
      (luma < level ? dark : lit) += 1;
    }
    if (level == 60.0) {
      EXPECT_EQ(dark, 0);
    } else if (level == 150.0) {
      EXPECT_GT(dark, 1000) << "the floor";
      EXPECT_GT(lit, 10000) << "the wall";
    } else {
      EXPECT_EQ(lit, 0);
    }
  }
}

}  // namespace
}  // namespace locstudio
