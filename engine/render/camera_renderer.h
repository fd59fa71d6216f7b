#pragma once
// CameraRenderer: renders a WorldMesh (and people as patterned upright
// cylinders) through an ideal pinhole camera into an RGB8 colour image and a
// metric depth image. OpenGL 3.3 core through a GlGetProcFn, so it runs on
// an OffscreenContext (simulator, batch) or on the GUI's context.
//
// Camera frame: the optical frame, z forward, x right, y down. A point p_c
// projects to pixel u = fx x/z + cx, v = fy y/z + cy, with pixel centres at
// integer (u, v) and row 0 at the top. Depth is z (not the ray length), as
// RGB-D sensors report it, written as a float by the fragment shader (no
// depth-buffer linearization), 0 where nothing is within [near, far].
//
// The mesh and its atlas are uploaded once in Create; each Render draws into
// a framebuffer the renderer owns (RGBA8 colour and an R32F attachment for
// the linear depth) and reads it back with glReadPixels into reused
// buffers. Destroy the renderer while its context is current.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/render/gl_proc.h"
#include "engine/render/world_mesh.h"
#include "engine/sensors/image.h"

namespace locstudio {

struct PinholeIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
  double near_m = 0.1;
  double far_m = 100.0;

  Status Validate() const;
};

// A person seen by the camera: a walking body on the floor
// (engine/render/person_mesh.h) that fits in the upright cylinder of
// radius_m and height_m at position.
struct CameraPerson {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double radius_m = 0.25;
  double height_m = 1.7;
  int id = 0;                   // picks the clothes, skin and hair
  double heading_rad = 0.0;     // the way the person faces (world frame)
  double walk_phase_rad = 0.0;  // the gait cycle: legs together at 0 and pi, apart at +-pi/2
};

class CameraRenderer {
 public:
  // Needs a GL 3.3 core context current on the calling thread.
  static Expected<std::unique_ptr<CameraRenderer>> Create(const GlGetProcFn& get_proc, const WorldMesh& mesh,
                                                          const PinholeIntrinsics& intrinsics);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }

  // Renders from T_world_camera (optical frame). `rgb` becomes width x height
  // x 3 kU8, `depth_m` width x height x 1 kF32 (metres, 0 = no surface);
  // either may be null. Their buffers are reused when the size matches.
  Status Render(const Pose3& T_world_camera, const std::vector<CameraPerson>& people, Image* rgb, Image* depth_m);

  // OpenGL clip matrix of the intrinsics for the optical frame (row 0 of the
  // image at the top after the readback flip).
  static Eigen::Matrix4d ProjectionMatrix(const PinholeIntrinsics& k);

 private:
  CameraRenderer() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PinholeIntrinsics intrinsics_;
};

}  // namespace locstudio
