#pragma once
// The hybrid map's OctoMap in the 3-D view: its occupied leaves
// (maps/octomap_voxels.h) as RenderScene voxels, which the renderer's voxel
// layer draws as lit cubes coloured by height (voxel_layer.h), over the
// localization grid. For the studio's 3-D view and the report's render.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/render/render_scene.h"
#include "maps/hybrid_map.h"
#include "maps/octomap_voxels.h"

namespace locstudio {

struct OctomapViewOptions {
  // Leaves whose centre is above this height are left out (nullopt: none),
  // so a ceiling the camera saw does not hide the rooms from above.
  std::optional<double> max_z_m;
  // Without max_z_m: leave out a ceiling found by CeilingHeight (below).
  bool hide_ceiling = false;
  // Above this many voxels, every k-th is kept (k the smallest that fits),
  // so a large map stays drawable; 0 = no limit.
  std::size_t max_voxels = 2'000'000;
};

// The height of a ceiling in `voxels`, or nullopt: the highest layer one
// leaf thick (leaves of the finest size, binned by centre height) that is
// above the median height and holds at least 10 % of those leaves. Walls
// spread over their whole height (a 2.5 m wall at 5 cm is 2 % a layer), a
// floor or a ceiling the camera saw is one dense layer.
std::optional<double> CeilingHeight(const OctomapVoxels& voxels);

// The occupied leaves as voxels (centre and edge length).
std::vector<RenderScene::Voxel> OctomapRenderVoxels(const OctomapVoxels& voxels, OctomapViewOptions options = {});

// A 3-D scene of `map`: its localization grid (borrowed: keep `map` alive
// while the scene is drawn), its OctoMap's voxels, framed to fit
// (fit_view), titled `title`. Errors: the map has no OctoMap, or its .bt
// bytes do not read (ReadOctomapVoxels' message).
Expected<RenderScene> OctomapScene(const HybridMap& map, const std::string& title,
                                   const OctomapViewOptions& options = {});

}  // namespace locstudio
