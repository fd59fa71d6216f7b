#include "engine/io/image_io.h"

#include "engine/core/file_util.h"
#include "maps/image_codec.h"

namespace locstudio {

Expected<Image> ReadImage(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const std::string bytes, ReadFileToString(path));
  if (bytes.empty()) return ParseError(path, 0, "expected an image file, got an empty file");
  return DecodeImage(bytes, path);
}

Status WritePng(const std::string& path, const Image& image) {
  auto png = EncodePng(image);
  if (!png.ok()) return Status(png.status().code(), path + ": " + png.status().message());
  return WriteFileAtomic(path, *png);
}

ImageLoader MakeFileImageLoader() {
  return [](const std::string& path) { return ReadImage(path); };
}

}  // namespace locstudio
