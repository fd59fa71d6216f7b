#include "engine/io/map_publish.h"

#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/sha256.h"

namespace locstudio::map_internal {

Status PublishMapPair(const std::string& yaml_path, const std::string& pgm, const std::string& current_image,
                      const MapYamlText& yaml_text) {
  namespace fs = std::filesystem;
  const fs::path yaml(yaml_path);
  const std::string stem = yaml.stem().string();
  const std::string image = stem + ".pgm", next = stem + ".next.pgm";
  const auto at = [&](const std::string& name) { return (yaml.parent_path() / name).string(); };
  const std::string sha = Sha256Hex(pgm);
  if (current_image == image) {
    // The current YAML names <stem>.pgm: publish the new map under the other
    // name first.
    LS_RETURN_IF_ERROR(WriteFileAtomic(at(next), pgm));
    LS_RETURN_IF_ERROR(WriteFileAtomic(yaml_path, yaml_text(next, sha)));
  }
  LS_RETURN_IF_ERROR(WriteFileAtomic(at(image), pgm));
  LS_RETURN_IF_ERROR(WriteFileAtomic(yaml_path, yaml_text(image, sha)));
  if (current_image == image || current_image == next) {
    std::error_code ec;
    fs::remove(at(next), ec);
  }
  return Status::Ok();
}

}  // namespace locstudio::map_internal
