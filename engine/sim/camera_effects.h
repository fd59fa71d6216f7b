#pragma once
// INTERNAL to engine/sim: what makes the simulated RGB-D camera honest for
// visual odometry (CameraSim::Finish applies them to the clean render, before
// the sensor noise). They model the failure modes of "Accurate 3D
// Localization Using RGB-TOF Camera and IMU for Industrial Mobile Robots",
// Sec. 5: blurry RGB images during fast motion (about 1 m/s and more, and
// turns) and too few valid features; the paper gives no blur or depth-return
// model, so the choices below are ours.
//
// Motion blur (camera.exposure): the shutter is open for `exposure` seconds
// centred on the frame's stamp, and the camera moves with a constant twist
// meanwhile (the base's v and omega at the stamp, through the mount). Each
// pixel's colour is the mean of the clean image along the pixel's own
// image-space motion over the exposure: from its depth z and the twist, the
// motion field of a static scene (Longuet-Higgins & Prazdny 1980)
//   du/dt = fx [(-vx + x vz) / z + x y wx - (1 + x^2) wy + y wz]
//   dv/dt = fy [(-vy + y vz) / z + (1 + y^2) wx - x y wy - x wz]
// (x, y the normalized coordinates, v and w the camera's linear and angular
// velocity in the optical frame; z = 0, no surface, counts as infinitely
// far: rotation only). The pixel becomes the mean of the image over the
// segment u +- (exposure / 2) du/dt: the box integral along the segment's
// dominant axis (from running sums of the rows or the columns, so the cost
// does not grow with the length), on the nearest row (column) across it,
// split where the segment crosses into the next one; beyond the image the
// edge pixels extend. Under half a pixel the pixel stays as rendered;
// segments longer than 255 pixels are cut to 255.
// So the blur length is proportional to the
// image-space speed: rotation blurs everything, translation blurs near
// surfaces more. The motion is taken at the output pixel (a gather), so a
// near object's blur does not spill over the background; depth is not
// blurred (a ToF / structured-light depth image is not an average of the
// exposure in the same way, and the depth's own noise stays per pixel).
//
// Lens blur (camera.psf_sigma): a separable Gaussian of that sigma (pixels,
// truncated at 2.5 sigma, at least one pixel each side, edges clamped). The
// renderer draws without anti-aliasing, so straight edges become 1-pixel
// staircases on which corner detectors fire; a real lens and sensor never
// resolve those.
//
// Invalid depth: (a) grazing surfaces: where the angle between the viewing
// ray and the surface normal exceeds camera.max_incidence_deg, depth = 0
// (too little light comes back at flat angles). The normal is the cross
// product of the back-projected neighbours in u and in v, each taken on the
// side whose depth differs less (so occlusion edges do not count as
// grazing). (b) dark surfaces: where the clean image's intensity (Rec. 601
// luma of the colour, our stand-in for the infrared reflectivity) is below
// camera.dark_level, depth = 0 (the return is too weak). 0 turns either off.

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio::sim_internal {

// The camera's velocity in its own optical frame.
struct CameraTwist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // m/s, of the camera origin
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // rad/s
};

// The twist of a camera mounted at T_base_camera on a planar base that
// drives forward at v_mps and turns at omega_rps (about its z axis).
CameraTwist TwistOfCamera(const Pose3& T_base_camera, double v_mps, double omega_rps);

// The image-space displacement (pixels) of pixel (u, v) at depth z (0 = far)
// over `exposure_s` under `twist`.
Eigen::Vector2d PixelMotion(const CameraInfo& k, const CameraTwist& twist, double u, double v, double z,
                            double exposure_s);

// Blurs `rgb` (RGB8, the clean render) along each pixel's motion; `depth_m`
// is the clean float depth of the same size. No-op when exposure_s <= 0.
void ApplyMotionBlur(const CameraInfo& k, const CameraTwist& twist, double exposure_s, const Image& depth_m,
                     Image* rgb);

// Blurs `rgb` (RGB8) with the lens's Gaussian; no-op when sigma_px <= 0.
void ApplyLensBlur(double sigma_px, Image* rgb);

// Sets depth_m to 0 on grazing (max_incidence_deg > 0) and dark
// (dark_level > 0) pixels; `rgb` is the clean, unblurred colour.
void InvalidateDepth(const CameraInfo& k, double max_incidence_deg, double dark_level, const Image& rgb,
                     Image* depth_m);

}  // namespace locstudio::sim_internal
