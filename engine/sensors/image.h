#pragma once
// A plain image buffer owned by the engine (no OpenCV in our headers).

#include <cstdint>
#include <vector>

namespace locstudio {

enum class PixelType : std::uint8_t { kU8, kU16, kF32 };

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1 (grey, depth) or 3 (RGB, in that byte order)
  PixelType type = PixelType::kU8;
  std::vector<std::uint8_t> data;  // row-major, tightly packed

  bool empty() const { return width == 0 || height == 0; }
  std::size_t BytesPerPixel() const;
};

// The standard deviation of an 8-bit image's grey levels (the mean of its
// channels), over every 4th pixel of every 4th row; 0 for an empty or
// non-8-bit image. A covered lens or a dark room gives a few grey levels
// at most: the keyframe builder and the relocalizer take such a frame as
// blind.
double GreyLevelStd(const Image& im);

}  // namespace locstudio
