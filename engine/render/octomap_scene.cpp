#include "engine/render/octomap_scene.h"

namespace locstudio {

std::vector<RenderScene::Voxel> OctomapRenderVoxels(const OctomapVoxels& voxels, const OctomapViewOptions& options) {
  std::size_t kept = 0;
  for (const OctomapVoxel& v : voxels.occupied) {
    if (!options.max_z_m || v.center.z() <= *options.max_z_m) ++kept;
  }
  const std::size_t step =
      options.max_voxels == 0 || kept <= options.max_voxels ? 1 : (kept + options.max_voxels - 1) / options.max_voxels;
  std::vector<RenderScene::Voxel> out;
  out.reserve(kept / step + 1);
  std::size_t i = 0;
  for (const OctomapVoxel& v : voxels.occupied) {
    if (options.max_z_m && v.center.z() > *options.max_z_m) continue;
    if (i++ % step != 0) continue;
    out.push_back({v.center.cast<float>(), static_cast<float>(v.size_m)});
  }
  return out;
}

Expected<RenderScene> OctomapScene(const HybridMap& map, const std::string& title, const OctomapViewOptions& options) {
  if (!map.octomap_bt) return NotFound("the map has no OctoMap (build it with build-map --octomap on)");
  LS_ASSIGN_OR_RETURN(const OctomapVoxels voxels, ReadOctomapVoxels(*map.octomap_bt, "map: octomap"));
  RenderScene scene;
  scene.grid = map.Grid(kLocalizationGrid);
  scene.voxels = OctomapRenderVoxels(voxels, options);
  scene.title = title;
  scene.view = RenderScene::ViewMode::k3D;
  scene.fit_view = true;
  scene.scale_bar = false;
  scene.north_arrow = false;
  return scene;
}

}  // namespace locstudio
