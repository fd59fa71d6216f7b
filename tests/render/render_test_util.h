#pragma once
// Shared helpers of the render tests: pixels of an RGB Image, and where to
// leave rendered images for a human to look at.

#include <ostream>
#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "engine/sensors/image.h"

namespace locstudio::testing {

struct Rgb {
  int r = 0, g = 0, b = 0;
  int operator[](int i) const { return i == 0 ? r : i == 1 ? g : b; }
  bool operator==(const Rgb&) const = default;
  friend std::ostream& operator<<(std::ostream& os, const Rgb& p) {
    return os << "(" << p.r << ", " << p.g << ", " << p.b << ")";
  }
};

inline Rgb PixelAt(const Image& image, int x, int y) {
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) *
      static_cast<std::size_t>(image.channels);
  return {image.data[i], image.data[i + 1], image.data[i + 2]};
}

inline bool IsDark(const Rgb& p) { return p[0] < 80 && p[1] < 80 && p[2] < 80; }
inline bool IsLight(const Rgb& p) { return p[0] > 235 && p[1] > 235 && p[2] > 235; }

// Folder for rendered images: $LOCSTUDIO_RENDER_OUT, else
// <tmp>/locstudio_render_test (kept after the run, for inspection).
inline std::filesystem::path RenderOutDir() {
  const char* env = std::getenv("LOCSTUDIO_RENDER_OUT");
  std::filesystem::path dir = env != nullptr && *env != '\0'
                                  ? std::filesystem::path(env)
                                  : std::filesystem::temp_directory_path() / "locstudio_render_test";
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace locstudio::testing
