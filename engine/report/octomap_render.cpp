#include "engine/report/octomap_render.h"

#include <cstdio>

#include "engine/render/octomap_scene.h"
#include "engine/render/render_to_image.h"
#include "maps/octomap_voxels.h"

namespace locstudio {

Expected<std::optional<OctomapRender>> RenderOctomapImage(const HybridMap& map, const std::string& title, int width_px,
                                                          int height_px) {
  if (!map.octomap_bt) return std::optional<OctomapRender>();
  LS_ASSIGN_OR_RETURN(const OctomapVoxels voxels, ReadOctomapVoxels(*map.octomap_bt, "map: octomap"));
  OctomapViewOptions view;
  view.hide_ceiling = true;
  const std::optional<double> ceiling = CeilingHeight(voxels);
  LS_ASSIGN_OR_RETURN(RenderScene scene, OctomapScene(map, title, view));
  OctomapRender out;
  LS_ASSIGN_OR_RETURN(out.image, RenderToImage(scene, width_px, height_px));
  char text[200];
  std::snprintf(text, sizeof text, "The OctoMap of the map's depth images: %zu occupied voxels at %.3g m",
                voxels.occupied.size(), voxels.resolution_m);
  out.caption = text;
  if (ceiling) {
    std::snprintf(text, sizeof text, " (the ceiling at %.2f m hidden)", *ceiling);
    out.caption += text;
  }
  out.caption += ".";
  return std::optional<OctomapRender>(std::move(out));
}

}  // namespace locstudio
