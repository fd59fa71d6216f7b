#pragma once
// The report's OctoMap render (octomap.png): the hybrid map's OctoMap
// (maps/hybrid_map.h HybridMap::octomap_bt) in the 3-D voxel layer over the
// localization grid, a ceiling the camera saw left out so the rooms show
// from above (engine/render/octomap_scene.h), rendered offscreen (OSMesa).

#include <optional>
#include <string>

#include "engine/core/status.h"
#include "engine/sensors/image.h"
#include "maps/hybrid_map.h"

namespace locstudio {

struct OctomapRender {
  Image image;
  // "The OctoMap of the map's depth images: 831916 occupied voxels at 0.05 m (ceiling at 2.48 m hidden)."
  std::string caption;
};

// nullopt when the map has no OctoMap. Errors: .bt bytes that do not read
// (the message says what is wrong), no offscreen context.
Expected<std::optional<OctomapRender>> RenderOctomapImage(const HybridMap& map, const std::string& title, int width_px,
                                                          int height_px);

}  // namespace locstudio
