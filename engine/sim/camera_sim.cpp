#include "engine/sim/camera_sim.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "engine/sim/camera_effects.h"
#include "maps/raycast.h"

namespace locstudio {

namespace {

constexpr std::size_t kGaussianTable = 1 << 16;
constexpr int kOccupiedMin = 65;

// splitmix64 (Steele, Lea & Flood 2014): four 16-bit table indices a call.
class IndexStream {
 public:
  explicit IndexStream(std::uint64_t seed) : state_(seed) {}
  std::uint32_t Next() {
    if (left_ == 0) {
      std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      word_ = z ^ (z >> 31);
      left_ = 4;
    }
    const auto v = static_cast<std::uint32_t>(word_ & 0xffffu);
    word_ >>= 16;
    --left_;
    return v;
  }

 private:
  std::uint64_t state_;
  std::uint64_t word_ = 0;
  int left_ = 0;
};

}  // namespace

Pose3 CameraMount(const CameraSettings& s) {
  Eigen::Matrix3d optical;  // columns: the optical x, y, z axes in the base frame (x forward, z up)
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(s.pitch_rad, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix() *
                            optical;
  return Pose3(Eigen::Quaterniond(r), Eigen::Vector3d(s.x_m, s.y_m, s.height_m));
}

CameraInfo MakeCameraInfo(const CameraSettings& s) {
  CameraInfo info;
  info.width = s.width;
  info.height = s.height;
  info.fx = s.fx;
  info.fy = s.fy;
  info.cx = s.CxOrCentre();
  info.cy = s.CyOrCentre();
  info.depth_scale = 5000.0;
  return info;
}

Expected<std::unique_ptr<CameraSim>> CameraSim::Create(const CameraSettings& settings, const World& world,
                                                       const std::string& default_appearance, std::uint64_t noise_seed,
                                                       std::uint64_t texture_seed, const GlGetProcFn& get_proc) {
  LS_RETURN_IF_ERROR(settings.Validate());
  std::unique_ptr<CameraSim> cam(new CameraSim());
  cam->settings_ = settings;
  cam->info_ = MakeCameraInfo(settings);
  cam->T_base_camera_ = CameraMount(settings);
  cam->rng_ = Rng(noise_seed);
  cam->gaussian_.resize(kGaussianTable);
  for (float& g : cam->gaussian_) g = static_cast<float>(cam->rng_.Gaussian(0.0, 1.0));
  double mean = 0.0, sq = 0.0;
  for (float g : cam->gaussian_) mean += static_cast<double>(g);
  mean /= kGaussianTable;
  for (float g : cam->gaussian_) sq += (static_cast<double>(g) - mean) * (static_cast<double>(g) - mean);
  const double sd = std::sqrt(sq / kGaussianTable);
  for (float& g : cam->gaussian_) g = static_cast<float>((static_cast<double>(g) - mean) / sd);
  // Colours are integers, so round(c + sigma g) = c + round(sigma g).
  cam->color_delta_.resize(kGaussianTable);
  for (std::size_t i = 0; i < kGaussianTable; ++i) {
    const double d = std::nearbyint(settings.color_sigma * static_cast<double>(cam->gaussian_[i]));
    cam->color_delta_[i] = static_cast<std::int16_t>(std::clamp(d, -255.0, 255.0));
  }

  WorldMeshOptions options;
  options.wall_height_m = settings.wall_height_m;
  options.seed = texture_seed;
  const WallLook default_look = default_appearance == "plain" ? WallLook::kPlain : WallLook::kTextured;
  Expected<WorldMesh> mesh = InvalidArgument("camera: no world");
  if (world.has_walls()) {
    std::vector<MeshWall> walls;
    for (const WallSegment& w : world.walls()) {
      walls.push_back({w.a, w.b, w.appearance == "plain" ? WallLook::kPlain : WallLook::kTextured});
    }
    mesh = WorldMesh::FromWalls(std::move(walls), options);
  } else {
    mesh = WorldMesh::FromGrid(world.grid(), default_look, options, kOccupiedMin);
  }
  if (!mesh.ok()) return mesh.status();
  PinholeIntrinsics k;
  k.width = settings.width;
  k.height = settings.height;
  k.fx = settings.fx;
  k.fy = settings.fy;
  k.cx = cam->info_.cx;
  k.cy = cam->info_.cy;
  k.near_m = settings.near_m;
  k.far_m = settings.far_m;
  LS_ASSIGN_OR_RETURN(cam->renderer_, CameraRenderer::Create(get_proc, *mesh, k));
  return cam;
}

Expected<RgbdFrame> CameraSim::Capture(Timestamp stamp, const Pose2& T_world_base,
                                       const std::vector<CameraPerson>& people, const BaseVelocity& velocity) {
  LS_ASSIGN_OR_RETURN(Rendered rendered, Render(stamp, T_world_base, people, velocity));
  return Finish(std::move(rendered));
}

Expected<CameraSim::Rendered> CameraSim::Render(Timestamp stamp, const Pose2& T_world_base,
                                                const std::vector<CameraPerson>& people, const BaseVelocity& velocity) {
  const Pose3 T_world_camera = Pose3::FromPose2(T_world_base) * T_base_camera_;
  Rendered r;
  r.stamp = stamp;
  r.velocity = velocity;
  LS_RETURN_IF_ERROR(renderer_->Render(T_world_camera, people, &r.rgb, &r.depth_m));
  r.noise_seed = rng_.engine()();
  return r;
}

RgbdFrame CameraSim::Finish(Rendered rendered) const {
  // The lens and the motion blur first (the motion needs the clean depth),
  // then the depth returns (they need the clean, unblurred colour), then the
  // noise.
  const bool psf = settings_.psf_sigma_px > 0.0, blur = settings_.exposure_s > 0.0;
  const bool invalid = settings_.max_incidence_deg > 0.0 || settings_.dark_level > 0.0;
  Image clean_rgb;
  if ((psf || blur) && invalid) clean_rgb = rendered.rgb;
  if (psf) sim_internal::ApplyLensBlur(settings_.psf_sigma_px, &rendered.rgb);
  if (blur) {
    const sim_internal::CameraTwist twist =
        sim_internal::TwistOfCamera(T_base_camera_, rendered.velocity.v_mps, rendered.velocity.omega_rps);
    sim_internal::ApplyMotionBlur(info_, twist, settings_.exposure_s, rendered.depth_m, &rendered.rgb);
  }
  if (invalid) {
    sim_internal::InvalidateDepth(info_, settings_.max_incidence_deg, settings_.dark_level,
                                  psf || blur ? clean_rgb : rendered.rgb, &rendered.depth_m);
  }
  Image depth;
  AddNoise(rendered.depth_m, rendered.noise_seed, &rendered.rgb, &depth);
  RgbdFrame frame;
  frame.stamp = rendered.stamp;
  frame.depth_stamp = rendered.stamp;
  frame.SetRgb(std::move(rendered.rgb));
  frame.SetDepth(std::move(depth));
  return frame;
}

void CameraSim::AddNoise(const Image& depth_m, std::uint64_t seed, Image* rgb, Image* depth_raw) const {
  IndexStream index(seed);
  const std::size_t n = static_cast<std::size_t>(depth_m.width) * static_cast<std::size_t>(depth_m.height);
  depth_raw->width = depth_m.width;
  depth_raw->height = depth_m.height;
  depth_raw->channels = 1;
  depth_raw->type = PixelType::kU16;
  depth_raw->data.resize(n * 2);
  const float* z = reinterpret_cast<const float*>(depth_m.data.data());
  std::uint16_t* raw = reinterpret_cast<std::uint16_t*>(depth_raw->data.data());
  const float a = static_cast<float>(settings_.depth_sigma_a_m), b = static_cast<float>(settings_.depth_sigma_b_per_m);
  const float max_depth = static_cast<float>(settings_.max_depth_m);
  const float scale = static_cast<float>(info_.depth_scale);
  const bool depth_noise = a > 0.0f || b > 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const float d = z[i];
    std::uint16_t v = 0;
    if (d > 0.0f && d <= max_depth) {
      const float noisy = depth_noise ? d + (a + b * d * d) * gaussian_[index.Next()] : d;
      const float units = noisy * scale + 0.5f;  // round half up (positive values)
      v = units < 1.0f ? 0 : units >= 65535.0f ? 65535 : static_cast<std::uint16_t>(units);
    }
    raw[i] = v;
  }
  if (settings_.color_sigma > 0.0) {
    for (std::uint8_t& c : rgb->data) {
      const int noisy = static_cast<int>(c) + color_delta_[index.Next()];
      c = static_cast<std::uint8_t>(std::clamp(noisy, 0, 255));
    }
  }
}

int CameraSim::CountVisible(const Pose2& T_world_base, const std::vector<CameraPerson>& people,
                            const OccupancyGrid& grid) const {
  const Pose3 T_world_camera = Pose3::FromPose2(T_world_base) * T_base_camera_;
  const Pose3 T_camera_world = T_world_camera.Inverse();
  const Eigen::Vector2d c = T_world_camera.translation().head<2>();
  int visible = 0;
  for (const CameraPerson& p : people) {
    const Eigen::Vector3d pc = T_camera_world * Eigen::Vector3d(p.position.x(), p.position.y(), 0.5 * p.height_m);
    if (pc.z() <= settings_.near_m) continue;
    const double u = info_.fx * pc.x() / pc.z() + info_.cx, v = info_.fy * pc.y() / pc.z() + info_.cy;
    if (u < -0.5 || u > info_.width - 0.5 || v < -0.5 || v > info_.height - 0.5) continue;
    const Eigen::Vector2d to = p.position - c;
    const double distance = to.norm();
    if (distance > settings_.people_range_m) continue;
    const double reach = distance - p.radius_m;  // to the near side
    if (reach > 0.0 && !grid.empty()) {
      const double hit = CastRay(grid, c, std::atan2(to.y(), to.x()), reach, kOccupiedMin);
      if (hit < reach - grid.resolution()) continue;  // a wall is in between
    }
    ++visible;
  }
  return visible;
}

}  // namespace locstudio
