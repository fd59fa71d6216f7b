#include "engine/render/octomap_scene.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace locstudio {

std::optional<double> CeilingHeight(const OctomapVoxels& voxels) {
  const double res = voxels.resolution_m;
  if (!(res > 0.0)) return std::nullopt;
  std::map<long, std::size_t> layers;  // layer index floor(z / res) -> finest leaves in it
  std::vector<double> z;
  for (const OctomapVoxel& v : voxels.occupied) {
    if (v.size_m > 1.5 * res) continue;
    ++layers[std::lround(std::floor(v.center.z() / res))];
    z.push_back(v.center.z());
  }
  if (z.size() < 100) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  const double median = z[z.size() / 2];
  for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
    const double layer_z = (static_cast<double>(it->first) + 0.5) * res;
    if (layer_z <= median) break;
    if (static_cast<double>(it->second) >= 0.1 * static_cast<double>(z.size())) return layer_z;
  }
  return std::nullopt;
}

std::vector<RenderScene::Voxel> OctomapRenderVoxels(const OctomapVoxels& voxels, OctomapViewOptions options) {
  if (!options.max_z_m && options.hide_ceiling) {
    if (const auto ceiling = CeilingHeight(voxels)) options.max_z_m = *ceiling - 1.5 * voxels.resolution_m;
  }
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
