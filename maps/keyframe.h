#pragma once
// Keyframe: one camera view of the hybrid map's keyframe library (section 4
// of "A Study of Sensor-Fusion Mechanism for Mobile Robot Global
// Localization", Chen et al.): the colour and depth images, the pose the
// robot had when they were taken, the GIST descriptor that retrieval
// compares (section 5.1) and the ORB features with their 3-D points that
// the PnP refinement matches against (section 5.3).
//
// Frames (engine/core/pose.h): T_map_base maps base-frame points into the
// map frame; T_base_camera maps camera-frame points (optical frame: x right,
// y down, z forward) into the base frame; so a keypoint's 3-D point in the
// map frame is T_map_base * T_base_camera * p_camera.
//
// Images are kept as the PNG bytes the file stores (a library of thousands
// of keyframes decoded would not fit in memory); DecodeRgb / DecodeDepth
// decode one on demand.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_types.h"
#include "maps/image_codec.h"

namespace locstudio {

// Values in a keyframe's GIST descriptor; the layout is engine/vision/gist.h's
// (its kGistSize: maps cannot include vision, so the builder,
// engine/vision/keyframe_builder.cpp, asserts the two agree).
inline constexpr std::size_t kKeyframeGistSize = 960;
// Bytes in one ORB (rBRIEF) descriptor: 256 binary tests.
inline constexpr std::size_t kOrbDescriptorBytes = 32;

using OrbDescriptor = std::array<std::uint8_t, kOrbDescriptorBytes>;

// An ORB keypoint as OpenCV's detector reports it, in the pixel coordinates
// of the keyframe's colour image (x right, y down; the top-left pixel's
// centre is (0, 0), as in OpenCV).
struct OrbKeypoint {
  float x_px = 0.0f;
  float y_px = 0.0f;
  float size_px = 0.0f;     // diameter of the described neighbourhood
  float angle_deg = -1.0f;  // orientation in [0, 360), clockwise in the image; -1 when none
  float response = 0.0f;    // detector (Harris) score
  std::int32_t octave = 0;  // pyramid level the keypoint was found at

  bool operator==(const OrbKeypoint&) const = default;
};

struct Keyframe {
  std::int64_t id = 0;  // unique in the library; stable across saves
  Timestamp stamp = 0;  // stamp of the colour image
  // Intrinsics of the colour camera; the depth image is registered to it
  // (same size, pixel for pixel) and holds depth_scale units per metre.
  CameraInfo camera;
  Pose3 T_map_base;         // robot base in the map frame when the image was taken
  Pose3 T_base_camera;      // camera optical frame in the base frame
  std::string rgb_png;      // 8-bit RGB (or grey) PNG
  std::string depth_png;    // 16-bit grey PNG, camera.depth_scale units per metre, 0 = no depth
  std::vector<float> gist;  // kKeyframeGistSize values (engine/vision/gist.h layout)
  std::vector<OrbKeypoint> keypoints;
  std::vector<OrbDescriptor> descriptors;  // one per keypoint, same order
  // One per keypoint, same order: the keypoint's 3-D point in the map frame
  // (metres), back-projected from the depth image; nullopt where the depth
  // image has no valid depth at the keypoint.
  std::vector<std::optional<Eigen::Vector3d>> points_map;

  Pose3 T_map_camera() const { return T_map_base * T_base_camera; }
  // Keypoints that have a 3-D point.
  std::size_t PointCount() const;
  // The per-keypoint arrays agree in length, the GIST has kKeyframeGistSize values,
  // the intrinsics are positive; the message names the keyframe's id.
  Status Validate() const;
};

// The images, decoded (maps/image_codec.h).
Expected<Image> DecodeRgb(const Keyframe& keyframe);
Expected<Image> DecodeDepth(const Keyframe& keyframe);

}  // namespace locstudio
