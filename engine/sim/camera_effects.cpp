#include "engine/sim/camera_effects.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/core/check.h"

namespace locstudio::sim_internal {

namespace {

// Pixel motion per second of exposure, per unit inverse depth and constant
// part, for one pixel: (du, dv) = (a_u + b_u / z, a_v + b_v / z) * exposure.
struct Flow {
  float fx, fy, cx, cy;
  float vx, vy, vz, wx, wy, wz;
};

Flow MakeFlow(const CameraInfo& k, const CameraTwist& t, double exposure_s) {
  const float e = static_cast<float>(exposure_s);
  return {static_cast<float>(k.fx),
          static_cast<float>(k.fy),
          static_cast<float>(k.cx),
          static_cast<float>(k.cy),
          static_cast<float>(t.linear.x()) * e,
          static_cast<float>(t.linear.y()) * e,
          static_cast<float>(t.linear.z()) * e,
          static_cast<float>(t.angular.x()) * e,
          static_cast<float>(t.angular.y()) * e,
          static_cast<float>(t.angular.z()) * e};
}

// The motion field of a static scene (camera_effects.h), times the exposure.
inline void Displacement(const Flow& f, float u, float v, float z, float* du, float* dv) {
  const float x = (u - f.cx) / f.fx, y = (v - f.cy) / f.fy;
  const float inv = z > 0.0f ? 1.0f / z : 0.0f;
  *du = f.fx * ((-f.vx + x * f.vz) * inv + x * y * f.wx - (1.0f + x * x) * f.wy + y * f.wz);
  *dv = f.fy * ((-f.vy + y * f.vz) * inv + (1.0f + y * y) * f.wx - x * y * f.wy - x * f.wz);
}

// Mean colour of `src` along (u, v) + t (du, dv), t in [-1/2, 1/2], at `n`
// taps at the middles of n equal pieces, interpolated linearly along the dominant axis (nearest row or column
// across it), clamped to the image.
void SegmentMean(const std::uint8_t* src, int w, int h, float u, float v, float du, float dv, int n, float out[3]) {
  const bool along_u = std::fabs(du) >= std::fabs(dv);
  float acc[3] = {0.0f, 0.0f, 0.0f};
  const float step = 1.0f / static_cast<float>(n);
  for (int i = 0; i < n; ++i) {
    const float t = -0.5f + step * (static_cast<float>(i) + 0.5f);
    const float pu = std::clamp(u + t * du, 0.0f, static_cast<float>(w - 1));
    const float pv = std::clamp(v + t * dv, 0.0f, static_cast<float>(h - 1));
    const float major = along_u ? pu : pv;
    const int limit = along_u ? w - 1 : h - 1;
    const int i0 = std::min(static_cast<int>(major), limit);
    const int i1 = std::min(i0 + 1, limit);
    const float a = major - static_cast<float>(i0);
    const int minor = static_cast<int>((along_u ? pv : pu) + 0.5f);
    const std::size_t p0 = along_u ? (static_cast<std::size_t>(minor) * w + i0) * 3
                                   : (static_cast<std::size_t>(i0) * w + minor) * 3;
    const std::size_t p1 = along_u ? (static_cast<std::size_t>(minor) * w + i1) * 3
                                   : (static_cast<std::size_t>(i1) * w + minor) * 3;
    for (int c = 0; c < 3; ++c) {
      acc[c] += static_cast<float>(src[p0 + c]) + a * (static_cast<float>(src[p1 + c]) - static_cast<float>(src[p0 + c]));
    }
  }
  for (int c = 0; c < 3; ++c) out[c] = acc[c] / static_cast<float>(n);
}

}  // namespace

CameraTwist TwistOfCamera(const Pose3& T_base_camera, double v_mps, double omega_rps) {
  const Eigen::Vector3d w_base(0.0, 0.0, omega_rps);
  const Eigen::Vector3d v_base = Eigen::Vector3d(v_mps, 0.0, 0.0) + w_base.cross(T_base_camera.translation());
  const Eigen::Matrix3d R_camera_base = T_base_camera.rotation().toRotationMatrix().transpose();
  return {R_camera_base * v_base, R_camera_base * w_base};
}

Eigen::Vector2d PixelMotion(const CameraInfo& k, const CameraTwist& twist, double u, double v, double z,
                            double exposure_s) {
  const Flow f = MakeFlow(k, twist, exposure_s);
  float du = 0.0f, dv = 0.0f;
  Displacement(f, static_cast<float>(u), static_cast<float>(v), static_cast<float>(z), &du, &dv);
  return {du, dv};
}

void ApplyMotionBlur(const CameraInfo& k, const CameraTwist& twist, double exposure_s, const Image& depth_m,
                     Image* rgb) {
  if (exposure_s <= 0.0) return;
  if (twist.linear.squaredNorm() == 0.0 && twist.angular.squaredNorm() == 0.0) return;
  const int w = rgb->width, h = rgb->height;
  LS_CHECK(rgb->channels == 3 && rgb->type == PixelType::kU8) << "motion blur: RGB8 expected";
  LS_CHECK(depth_m.width == w && depth_m.height == h && depth_m.type == PixelType::kF32) << "motion blur: depth size";
  const std::vector<std::uint8_t> src = rgb->data;
  const float* z = reinterpret_cast<const float*>(depth_m.data.data());
  std::uint8_t* dst = rgb->data.data();
  const Flow f = MakeFlow(k, twist, exposure_s);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      float du = 0.0f, dv = 0.0f;
      Displacement(f, static_cast<float>(u), static_cast<float>(v), z[i], &du, &dv);
      const float extent = std::max(std::fabs(du), std::fabs(dv));
      if (extent < 0.25f) continue;  // under a quarter pixel: as rendered
      const int n = std::clamp(static_cast<int>(std::ceil(extent)), 2, kMaxBlurTaps);
      float mean[3];
      SegmentMean(src.data(), w, h, static_cast<float>(u), static_cast<float>(v), du, dv, n, mean);
      for (int c = 0; c < 3; ++c) dst[i * 3 + c] = static_cast<std::uint8_t>(std::min(255.0f, mean[c] + 0.5f));
    }
  }
}

namespace {

// The back-projected point of pixel (u, v) at depth z.
inline Eigen::Vector3f BackProject(const CameraInfo& k, int u, int v, float z) {
  return {z * static_cast<float>((u - k.cx) / k.fx), z * static_cast<float>((v - k.cy) / k.fy), z};
}

// The neighbour of depth `z` (at index `i`) whose depth differs less, of the
// two at offsets -step and +step (`has_lo`, `has_hi`: inside the image);
// returns its offset, 0 if neither has depth.
inline int CloserNeighbour(const float* depth, std::size_t i, std::ptrdiff_t step, bool has_lo, bool has_hi) {
  const float z = depth[i];
  const float lo = has_lo ? depth[i - step] : 0.0f, hi = has_hi ? depth[i + step] : 0.0f;
  if (lo <= 0.0f && hi <= 0.0f) return 0;
  if (lo <= 0.0f) return 1;
  if (hi <= 0.0f) return -1;
  return std::fabs(hi - z) < std::fabs(lo - z) ? 1 : -1;
}

bool Grazing(const CameraInfo& k, const float* depth, int w, int h, int u, int v, float cos2_max) {
  const std::size_t i = static_cast<std::size_t>(v) * w + u;
  const int su = CloserNeighbour(depth, i, 1, u > 0, u + 1 < w);
  const int sv = CloserNeighbour(depth, i, w, v > 0, v + 1 < h);
  if (su == 0 || sv == 0) return false;
  const Eigen::Vector3f p = BackProject(k, u, v, depth[i]);
  const Eigen::Vector3f tu = BackProject(k, u + su, v, depth[i + su]) - p;
  const Eigen::Vector3f tv = BackProject(k, u, v + sv, depth[static_cast<std::ptrdiff_t>(i) + sv * w]) - p;
  const Eigen::Vector3f n = tu.cross(tv);
  const float dot = n.dot(p);
  return dot * dot < cos2_max * n.squaredNorm() * p.squaredNorm();
}

}  // namespace

void InvalidateDepth(const CameraInfo& k, double max_incidence_deg, double dark_level, const Image& rgb,
                     Image* depth_m) {
  const bool grazing = max_incidence_deg > 0.0, dark = dark_level > 0.0;
  if (!grazing && !dark) return;
  const int w = depth_m->width, h = depth_m->height;
  LS_CHECK(rgb.width == w && rgb.height == h && rgb.channels == 3) << "invalid depth: RGB8 of the depth's size expected";
  float* out = reinterpret_cast<float*>(depth_m->data.data());
  std::vector<float> clean;
  if (grazing) clean.assign(out, out + static_cast<std::size_t>(w) * h);
  const double c = std::cos(max_incidence_deg * M_PI / 180.0);
  const float cos2_max = static_cast<float>(c * c);
  const int dark_x1000 = static_cast<int>(std::ceil(dark_level * 1000.0));
  const std::uint8_t* px = rgb.data.data();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (out[i] <= 0.0f) continue;
      const int luma_x1000 = 299 * px[i * 3] + 587 * px[i * 3 + 1] + 114 * px[i * 3 + 2];
      if ((dark && luma_x1000 < dark_x1000) || (grazing && Grazing(k, clean.data(), w, h, u, v, cos2_max))) {
        out[i] = 0.0f;
      }
    }
  }
}

}  // namespace locstudio::sim_internal
