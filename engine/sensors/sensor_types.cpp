#include "engine/sensors/sensor_types.h"

namespace locstudio {

std::size_t Image::BytesPerPixel() const {
  const std::size_t per_channel = type == PixelType::kU8 ? 1 : type == PixelType::kU16 ? 2 : 4;
  return per_channel * static_cast<std::size_t>(channels);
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
