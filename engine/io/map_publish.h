#pragma once
// INTERNAL to engine/io: how WriteMapServerMap publishes a map_server pair,
// <stem>.yaml beside <stem>.pgm, so that a reader (ours, map_server, nav2)
// sees the previous map or the new one at every instant, never the YAML of
// one write beside the image of another.
//
// The choice: the YAML is the commit point and names its image, so a new
// image never replaces the one the current YAML names.
//  - When the current YAML does not name <stem>.pgm (no map yet, or another
//    image): write <stem>.pgm, then the YAML (one rename publishes).
//  - When it does (rewriting a map): write <stem>.next.pgm, then a YAML
//    naming it (the new map is published), then <stem>.pgm again, then the
//    YAML naming <stem>.pgm, then remove <stem>.next.pgm. A kill anywhere
//    leaves a complete pair; the steady state is the plain pair users and
//    other tools expect.
// Each YAML carries image_sha256, so a pair torn some other way (a file
// copied by hand, an older writer killed) is refused by the reader.

#include <functional>
#include <string>

#include "engine/core/status.h"

namespace locstudio::map_internal {

// The YAML text for an image file name (relative to the YAML) and its hash.
using MapYamlText = std::function<std::string(const std::string& image, const std::string& image_sha256)>;

// `current_image`: the image the YAML at `yaml_path` names now ("" when
// there is none or it does not parse).
Status PublishMapPair(const std::string& yaml_path, const std::string& pgm, const std::string& current_image,
                      const MapYamlText& yaml_text);

}  // namespace locstudio::map_internal
