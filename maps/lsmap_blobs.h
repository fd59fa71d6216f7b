#pragma once
// Internal to maps/lsmap_*.cpp: the byte layouts of the .lsmap blobs, all
// little-endian, packed without padding (docs/formats.md, ".lsmap"):
//
//   gist         kKeyframeGistSize float32
//   keypoints    per keypoint: x_px, y_px, size_px, angle_deg, response
//                (float32 each), octave (int32): 24 bytes
//   descriptors  per keypoint: 32 bytes
//   points       per keypoint: has_point (uint8, 0 or 1), x_m, y_m, z_m
//                (float64 each; 0 without a point): 25 bytes
//   doubles      float64 each (camera distortion, region polygons as x, y pairs)
//
// The unpackers check the size against what the row says and name the blob
// in the message ("gist blob is 100 bytes, expected 3840").

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/core/status.h"
#include "maps/keyframe.h"

namespace locstudio::lsmap {

inline constexpr std::size_t kKeypointBytes = 24;
inline constexpr std::size_t kPointBytes = 25;

std::string PackFloats(const std::vector<float>& v);
std::string PackDoubles(const std::vector<double>& v);
std::string PackKeypoints(const std::vector<OrbKeypoint>& v);
std::string PackDescriptors(const std::vector<OrbDescriptor>& v);
std::string PackPoints(const std::vector<std::optional<Eigen::Vector3d>>& v);
std::string PackPolygon(const std::vector<Eigen::Vector2d>& v);

// `name` is the blob's name in messages; `count` the number of elements the
// row says it holds (values, keypoints, vertices).
Status UnpackFloats(std::string_view blob, std::size_t count, const char* name, std::vector<float>* out);
// Any multiple of 8 bytes.
Status UnpackDoubles(std::string_view blob, const char* name, std::vector<double>* out);
Status UnpackKeypoints(std::string_view blob, std::size_t count, std::vector<OrbKeypoint>* out);
Status UnpackDescriptors(std::string_view blob, std::size_t count, std::vector<OrbDescriptor>* out);
Status UnpackPoints(std::string_view blob, std::size_t count, std::vector<std::optional<Eigen::Vector3d>>* out);
Status UnpackPolygon(std::string_view blob, std::vector<Eigen::Vector2d>* out);

}  // namespace locstudio::lsmap
