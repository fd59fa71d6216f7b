#pragma once
// Image files <-> engine Images: the bytes of maps/image_codec.h on disk.
//
// Read: 8-bit grey stays 1 channel, 8-bit colour becomes RGB (OpenCV's BGR
// and BGRA are converted, alpha dropped), 16-bit grey (a depth PNG) stays
// kU16. Write: PNG, atomically (encoded in memory, then WriteFileAtomic).

#include <string>

#include "engine/core/status.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

// Decodes any format OpenCV reads (PNG, JPEG, ...). Errors name the file.
Expected<Image> ReadImage(const std::string& path);

// Writes `image` (1 or 3 channels, kU8 or kU16) as PNG.
Status WritePng(const std::string& path, const Image& image);

// A loader for RgbdFrame::SetLoader that reads the frame's paths with
// ReadImage.
ImageLoader MakeFileImageLoader();

}  // namespace locstudio
