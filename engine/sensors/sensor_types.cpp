#include "engine/sensors/sensor_types.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

std::size_t Image::BytesPerPixel() const {
  const std::size_t per_channel = type == PixelType::kU8 ? 1 : type == PixelType::kU16 ? 2 : 4;
  return per_channel * static_cast<std::size_t>(channels);
}

double GreyLevelStd(const Image& im) {
  if (im.empty() || im.type != PixelType::kU8 || im.channels < 1) return 0.0;
  double sum = 0.0, sum_sq = 0.0;
  std::size_t n = 0;
  const auto c = static_cast<std::size_t>(im.channels);
  for (int y = 0; y < im.height; y += 4) {
    for (int x = 0; x < im.width; x += 4) {
      const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(im.width) + x) * c;
      double v = 0.0;
      for (std::size_t k = 0; k < c; ++k) v += im.data[at + k];
      v /= static_cast<double>(c);
      sum += v, sum_sq += v * v, ++n;
    }
  }
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum_sq / static_cast<double>(n) - mean * mean));
}

Expected<std::shared_ptr<const Image>> RgbdFrame::Load(const std::string& path,
                                                       std::shared_ptr<const Image>& slot) const {
  if (slot) return slot;
  if (path.empty()) return NotFound("RGB-D frame at t=" + FormatSeconds(stamp) + " has no image buffer or path");
  if (!loader_) return Unsupported(path + ": no image loader set for this frame");
  LS_ASSIGN_OR_RETURN(Image image, loader_(path));
  slot = std::make_shared<const Image>(std::move(image));
  return slot;
}

Expected<std::shared_ptr<const Image>> RgbdFrame::Rgb() const { return Load(rgb_path, rgb_); }
Expected<std::shared_ptr<const Image>> RgbdFrame::Depth() const { return Load(depth_path, depth_); }

}  // namespace locstudio
