#include "engine/sim/camera_effects.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "engine/core/check.h"

namespace locstudio::sim_internal {

namespace {

constexpr float kMaxBlurPixels = 255.0f;  // longer segments are cut to this (modular sums)

// The intrinsics and the twist times the exposure (the camera's motion
// while the shutter is open), for the motion field below.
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

// Running sums of an RGB8 image along its rows (lines = rows, n = width)
// or its columns (lines = columns, n = height): sum[(l (n + 1) + j) 3 + c]
// is the sum of channel c over the first j pixels of line l, modulo 2^16
// (differences over up to 257 pixels are exact; segments are capped at
// kMaxBlurPixels).
struct LineSums {
  int lines = 0, n = 0;
  std::unique_ptr<std::uint16_t[]> sum;

  void Build(const std::uint8_t* src, int w, int h, bool columns) {
    lines = columns ? w : h;
    n = columns ? h : w;
    sum.reset(new std::uint16_t[static_cast<std::size_t>(lines) * (n + 1) * 3]);  // every entry is set below
    const std::size_t stride = columns ? static_cast<std::size_t>(w) * 3 : 3;
    for (int l = 0; l < lines; ++l) {
      std::uint16_t* s = &sum[static_cast<std::size_t>(l) * (n + 1) * 3];
      const std::uint8_t* px = src + (columns ? static_cast<std::size_t>(l) * 3 : static_cast<std::size_t>(l) * w * 3);
      s[0] = s[1] = s[2] = 0;
      for (int j = 0; j < n; ++j, px += stride, s += 3) {
        s[3] = static_cast<std::uint16_t>(s[0] + px[0]);
        s[4] = static_cast<std::uint16_t>(s[1] + px[1]);
        s[5] = static_cast<std::uint16_t>(s[2] + px[2]);
      }
    }
  }

  // The integral of line l from x0 to x1 (pixel j covers [j - 1/2, j + 1/2),
  // the end pixels extend beyond the image), added to out.
  void Add(int l, float x0, float x1, float out[3]) const {
    const std::uint16_t* s = &sum[static_cast<std::size_t>(l) * (n + 1) * 3];
    const float y0 = x0 + 0.5f, y1 = x1 + 0.5f;
    const int j0 = std::clamp(static_cast<int>(y0), 0, n - 1), j1 = std::clamp(static_cast<int>(y1), 0, n - 1);
    const float f0 = y0 - static_cast<float>(j0), f1 = y1 - static_cast<float>(j1);  // outside [0, 1]: extrapolates
    const std::uint16_t* a = s + j0 * 3;
    const std::uint16_t* b = s + j1 * 3;
    for (int c = 0; c < 3; ++c) {
      const auto whole = static_cast<std::uint16_t>(b[c] - a[c]);
      const auto pa = static_cast<std::uint16_t>(a[c + 3] - a[c]), pb = static_cast<std::uint16_t>(b[c + 3] - b[c]);
      out[c] += static_cast<float>(whole) + f1 * static_cast<float>(pb) - f0 * static_cast<float>(pa);
    }
  }
};

// floor(m + 1/2) without a libm call, for m > -4096 (lines beyond -4096
// are clamped to line 0 anyway).
inline int RoundToLine(float m) { return static_cast<int>(std::max(m, -4096.0f) + 4096.5f) - 4096; }

// Mean colour along the segment from (a, m0) to (b, m0 + (b - a) slope) in
// (major, minor) coordinates, a < b, |slope| <= 1: the box integral of the
// image (nearest line across the segment), piece by piece where the segment
// crosses from one line to the next.
void SegmentMean(const LineSums& sums, float a, float b, float m0, float slope, float out[3]) {
  float acc[3] = {0.0f, 0.0f, 0.0f};
  int line = RoundToLine(m0);
  const int last = RoundToLine(m0 + (b - a) * slope);
  if (line == last) {
    sums.Add(std::clamp(line, 0, sums.lines - 1), a, b, acc);
  } else {
    const int step = slope > 0.0f ? 1 : -1;
    const float inv_slope = 1.0f / slope;
    float x = a;
    for (; line != last + step && x < b; line += step) {
      const float end =
          line == last
              ? b
              : std::clamp(a + (static_cast<float>(line) + 0.5f * static_cast<float>(step) - m0) * inv_slope, x, b);
      sums.Add(std::clamp(line, 0, sums.lines - 1), x, end, acc);
      x = end;
    }
  }
  const float inv = 1.0f / (b - a);
  for (int c = 0; c < 3; ++c) out[c] = acc[c] * inv;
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

namespace {

// Blurs rows [v0, v1) of dst from the clean image's line sums.
void BlurRows(const Flow& f, const float* z, const LineSums& rows, const LineSums& columns, int w, int v0, int v1,
              std::uint8_t* dst) {
  for (int v = v0; v < v1; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      float du = 0.0f, dv = 0.0f;
      Displacement(f, static_cast<float>(u), static_cast<float>(v), z[i], &du, &dv);
      const bool along_u = std::fabs(du) >= std::fabs(dv);
      const float major = along_u ? du : dv, minor = along_u ? dv : du;
      if (std::fabs(major) < 0.5f) continue;  // under half a pixel: as rendered
      const float pm = static_cast<float>(along_u ? u : v), pn = static_cast<float>(along_u ? v : u);
      const float half = std::min(0.5f * std::fabs(major), 0.5f * kMaxBlurPixels), slope = minor / major;
      float mean[3];
      SegmentMean(along_u ? rows : columns, pm - half, pm + half, pn - half * slope, slope, mean);
      for (int c = 0; c < 3; ++c) dst[i * 3 + c] = static_cast<std::uint8_t>(std::clamp(mean[c] + 0.5f, 0.0f, 255.0f));
    }
  }
}

}  // namespace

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
  // Two threads: the row and the column sums, then the top and the bottom
  // half of the image (disjoint rows, so the bytes do not depend on them).
  LineSums rows, columns;
  std::thread helper([&] { columns.Build(src.data(), w, h, true); });
  rows.Build(src.data(), w, h, false);
  helper.join();
  const int mid = h / 2;
  std::thread top([&] { BlurRows(f, z, rows, columns, w, 0, mid, dst); });
  BlurRows(f, z, rows, columns, w, mid, h, dst);
  top.join();
}

namespace {

// acc[x] += w src[x] for x < n, in blocks of 16 of fixed length (loops the
// compiler vectorizes at -O2) and a scalar tail.
template <typename T>
void MultiplyAdd(int w, const T* __restrict src, std::size_t n, std::int32_t* __restrict acc) {
  std::size_t x = 0;
  for (; x + 16 <= n; x += 16) {
    for (int k = 0; k < 16; ++k) acc[x + k] += w * static_cast<std::int32_t>(src[x + k]);
  }
  for (; x < n; ++x) acc[x] += w * static_cast<std::int32_t>(src[x]);
}

}  // namespace

void ApplyLensBlur(double sigma_px, Image* rgb) {
  if (sigma_px <= 0.0) return;
  LS_CHECK(rgb->channels == 3 && rgb->type == PixelType::kU8) << "lens blur: RGB8 expected";
  const int w = rgb->width, h = rgb->height, r = std::max(1, static_cast<int>(std::ceil(2.5 * sigma_px)));
  std::vector<int> weight(2 * r + 1);  // fixed point, summing to 1 << 12
  std::vector<double> g(2 * r + 1);
  double total = 0.0;
  for (int i = -r; i <= r; ++i) total += g[i + r] = std::exp(-0.5 * i * i / (sigma_px * sigma_px));
  int fixed = 0;
  for (int i = 0; i <= 2 * r; ++i) fixed += weight[i] = static_cast<int>(std::lround(4096.0 * g[i] / total));
  weight[r] += 4096 - fixed;  // exact unit gain
  // Horizontal pass into `across` (times 16), over rows padded with their
  // end pixels; then the vertical pass over clamped rows. Both inner loops
  // run over whole rows of bytes, which the compiler vectorizes.
  const std::size_t row_len = static_cast<std::size_t>(w) * 3;
  std::vector<std::uint16_t> across(row_len * h);
  std::vector<std::uint8_t> padded((static_cast<std::size_t>(w) + 2 * r) * 3);
  std::vector<std::int32_t> acc(row_len);
  std::uint8_t* px = rgb->data.data();
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* row = px + v * row_len;
    for (int i = 0; i < r; ++i) {
      std::copy(row, row + 3, padded.begin() + 3 * i);
      std::copy(row + row_len - 3, row + row_len, padded.begin() + 3 * (w + r + i));
    }
    std::copy(row, row + row_len, padded.begin() + 3 * r);
    std::fill(acc.begin(), acc.end(), 0);
    for (int i = 0; i <= 2 * r; ++i) MultiplyAdd(weight[i], padded.data() + 3 * i, row_len, acc.data());
    std::uint16_t* out = across.data() + v * row_len;
    for (std::size_t x = 0; x < row_len; ++x) out[x] = static_cast<std::uint16_t>((acc[x] + 128) >> 8);
  }
  for (int v = 0; v < h; ++v) {
    std::fill(acc.begin(), acc.end(), 0);
    for (int i = -r; i <= r; ++i) {
      const std::uint16_t* src = across.data() + static_cast<std::size_t>(std::clamp(v + i, 0, h - 1)) * row_len;
      MultiplyAdd(weight[i + r], src, row_len, acc.data());
    }
    std::uint8_t* out = px + v * row_len;
    for (std::size_t x = 0; x < row_len; ++x) out[x] = static_cast<std::uint8_t>(std::min(255, (acc[x] + 32768) >> 16));
  }
}

namespace {

// Normalized image coordinates of the columns and rows, x = (u - cx) / fx.
struct Rays {
  std::vector<float> x, y;
  Rays(const CameraInfo& k, int w, int h) : x(w), y(h) {
    for (int u = 0; u < w; ++u) x[u] = static_cast<float>((u - k.cx) / k.fx);
    for (int v = 0; v < h; ++v) y[v] = static_cast<float>((v - k.cy) / k.fy);
  }
  // The back-projected point of pixel (u, v) at depth z.
  Eigen::Vector3f At(int u, int v, float z) const { return {z * x[u], z * y[v], z}; }
};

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

bool Grazing(const Rays& rays, const float* depth, int w, int h, int u, int v, float cos2_max) {
  const std::size_t i = static_cast<std::size_t>(v) * w + u;
  const int su = CloserNeighbour(depth, i, 1, u > 0, u + 1 < w);
  const int sv = CloserNeighbour(depth, i, w, v > 0, v + 1 < h);
  if (su == 0 || sv == 0) return false;
  const Eigen::Vector3f p = rays.At(u, v, depth[i]);
  const Eigen::Vector3f tu = rays.At(u + su, v, depth[i + su]) - p;
  const Eigen::Vector3f tv = rays.At(u, v + sv, depth[static_cast<std::ptrdiff_t>(i) + sv * w]) - p;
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
  LS_CHECK(rgb.width == w && rgb.height == h && rgb.channels == 3)
      << "invalid depth: RGB8 of the depth's size expected";
  float* out = reinterpret_cast<float*>(depth_m->data.data());
  std::vector<float> clean;
  if (grazing) clean.assign(out, out + static_cast<std::size_t>(w) * h);
  const double c = std::cos(max_incidence_deg * M_PI / 180.0);
  const float cos2_max = static_cast<float>(c * c);
  const int dark_x1000 = static_cast<int>(std::ceil(dark_level * 1000.0));
  const std::uint8_t* px = rgb.data.data();
  const Rays rays(k, w, h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (out[i] <= 0.0f) continue;
      const int luma_x1000 = 299 * px[i * 3] + 587 * px[i * 3 + 1] + 114 * px[i * 3 + 2];
      if ((dark && luma_x1000 < dark_x1000) || (grazing && Grazing(rays, clean.data(), w, h, u, v, cos2_max))) {
        out[i] = 0.0f;
      }
    }
  }
}

}  // namespace locstudio::sim_internal
