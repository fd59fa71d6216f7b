#include "maps/keyframe.h"

#include <cstring>
#include <limits>
#include <set>

namespace locstudio {

namespace {
std::string KeyframeName(const Keyframe& k) { return "keyframe " + std::to_string(k.id); }

}  // namespace

std::size_t Keyframe::PointCount() const {
  std::size_t n = 0;
  for (const auto& p : points_map) n += p.has_value() ? 1 : 0;
  return n;
}

Status Keyframe::Validate() const {
  const std::string name = KeyframeName(*this);
  if (gist.size() != kKeyframeGistSize) {
    return InvalidArgument(name + ": gist has " + std::to_string(gist.size()) + " values, expected " +
                           std::to_string(kKeyframeGistSize));
  }
  if (descriptors.size() != keypoints.size()) {
    return InvalidArgument(name + ": " + std::to_string(descriptors.size()) + " descriptors for " +
                           std::to_string(keypoints.size()) + " keypoints");
  }
  if (points_map.size() != keypoints.size()) {
    return InvalidArgument(name + ": " + std::to_string(points_map.size()) + " points for " +
                           std::to_string(keypoints.size()) + " keypoints");
  }
  if (camera.width <= 0 || camera.height <= 0 || !(camera.fx > 0.0) || !(camera.fy > 0.0)) {
    return InvalidArgument(name + ": camera needs a positive width, height, fx and fy");
  }
  if (!(camera.depth_scale > 0.0)) return InvalidArgument(name + ": camera.depth_scale must be positive");
  return Status::Ok();
}

Expected<Image> DecodeRgb(const Keyframe& keyframe) {
  LS_ASSIGN_OR_RETURN(Image image, DecodeImage(keyframe.rgb_png, KeyframeName(keyframe) + ": rgb"));
  if (image.type != PixelType::kU8) return Unsupported(KeyframeName(keyframe) + ": rgb: expected an 8-bit image");
  return image;
}

Expected<Image> DecodeDepth(const Keyframe& keyframe) {
  LS_ASSIGN_OR_RETURN(Image image, DecodeImage(keyframe.depth_png, KeyframeName(keyframe) + ": depth"));
  if (image.type != PixelType::kU16 || image.channels != 1) {
    return Unsupported(KeyframeName(keyframe) + ": depth: expected a 16-bit grey image");
  }
  return image;
}

}  // namespace locstudio
