#pragma once
// CameraSim: the simulator's RGB-D camera. Renders the world (walls extruded
// to camera.wall_height, floor, ceiling, people as walking bodies with head,
// torso, arms and legs in varied clothes, engine/render/person_mesh.h; the
// stream gives each the heading of their walk and a gait phase of one cycle
// per 1.4 m walked) through engine/render's CameraRenderer, adds the sensor noise
// and counts the people it can see (the ground truth of RGB-D people
// counting, VACF paper, Kang & Lee, Algorithm 2).
//
// Noise (CameraSettings): depth z + N(0, (a + b z^2)^2), quantized to
// CameraInfo::depth_scale units; colour + N(0, color_sigma^2) per channel.
// The normal deviates come from a fixed table (normalized to mean 0 and
// standard deviation 1) indexed by a splitmix64 stream seeded per frame
// from the camera's Rng: fast, and the same seed gives the same bytes.
//
// Before the noise, the clean render gets the VO failure modes of
// engine/sim/camera_effects.h (CameraSettings psf_sigma, exposure,
// max_incidence_deg, dark_level): a lens blur, motion blur from the base's
// velocity at the stamp, and no depth on grazing or dark surfaces.
//
// It renders on the GL context current on the calling thread (`get_proc`
// looks up its functions); destroy it while that context is current.

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/rng.h"
#include "engine/core/status.h"
#include "engine/render/camera_renderer.h"
#include "engine/render/gl_proc.h"
#include "engine/sensors/sensor_types.h"
#include "engine/sim/scenario.h"
#include "engine/sim/world.h"

namespace locstudio {

// T_base_camera of the settings (optical frame).
Pose3 CameraMount(const CameraSettings& settings);
// The intrinsics the log carries (depth_scale 5000, no distortion).
CameraInfo MakeCameraInfo(const CameraSettings& settings);

// The base's velocity at a frame's stamp (MotionState v and omega), for the
// motion blur.
struct BaseVelocity {
  double v_mps = 0.0;
  double omega_rps = 0.0;
};

class CameraSim {
 public:
  // `default_appearance` is the look of grid worlds' walls (wall worlds
  // carry one per wall). `texture_seed` picks the posters.
  static Expected<std::unique_ptr<CameraSim>> Create(const CameraSettings& settings, const World& world,
                                                     const std::string& default_appearance, std::uint64_t noise_seed,
                                                     std::uint64_t texture_seed, const GlGetProcFn& get_proc);

  // One frame at `stamp` from the robot at T_world_base moving at
  // `velocity` (colour and depth share the stamp).
  Expected<RgbdFrame> Capture(Timestamp stamp, const Pose2& T_world_base, const std::vector<CameraPerson>& people,
                              const BaseVelocity& velocity = {});

  // Capture in two halves, so that one frame's noise can be added on another
  // thread while the next frame renders: Render (on the GL thread, in frame
  // order) draws the frame and takes its noise seed; Finish (any thread)
  // adds the blur, the invalid depth and the noise. Finish(Render(...)) is
  // Capture(...), byte for byte.
  struct Rendered {
    Timestamp stamp = 0;
    Image rgb;
    Image depth_m;  // float metres, 0 = nothing
    std::uint64_t noise_seed = 0;
    BaseVelocity velocity;
  };
  Expected<Rendered> Render(Timestamp stamp, const Pose2& T_world_base, const std::vector<CameraPerson>& people,
                            const BaseVelocity& velocity = {});
  RgbdFrame Finish(Rendered rendered) const;

  // People whose centre (at half their height) projects into the image, lies
  // within people_range and is not hidden by a wall: the ray from the camera
  // to the person's near side is cast on `grid` (maps/raycast.h). People do
  // not hide each other here.
  int CountVisible(const Pose2& T_world_base, const std::vector<CameraPerson>& people, const OccupancyGrid& grid) const;

 private:
  CameraSim() : rng_(0) {}
  void AddNoise(const Image& depth_m, std::uint64_t seed, Image* rgb, Image* depth_raw) const;

  CameraSettings settings_;
  CameraInfo info_;
  Pose3 T_base_camera_;
  Rng rng_;
  std::vector<float> gaussian_;            // 65536 standard normal deviates
  std::vector<std::int16_t> color_delta_;  // round(color_sigma * gaussian_)
  std::unique_ptr<CameraRenderer> renderer_;
};

}  // namespace locstudio
