#pragma once
// locstudio-batch convert with an .lsmap (maps/lsmap_file.h) on either
// side: a hybrid map's parts exported in the formats other tools read, and
// a map_server map made into a hybrid map.
//
//   MAP.lsmap -> OUT.yaml   one grid (default: the localization grid) as map_server YAML + PGM
//   MAP.lsmap -> OUT.bt     the stored OctoMap bytes as they are (an error when the map has none)
//   MAP.lsmap -> FOLDER     the keyframe library (--to keyframes, or a name without extension):
//                             rgb/<id>.png, depth/<id>.png (the stored PNGs, byte for byte),
//                             poses.tum (T_map_base, one line per keyframe, by stamp),
//                             cameras.csv (intrinsics and T_base_camera per keyframe),
//                             gist.csv (one row per keyframe: id, stamp_s, g0 .. g959),
//                             orb.csv (one row per keypoint: id, index, keypoint, descriptor as hex,
//                                      its 3-D point in the map frame or empty fields)
//   MAP.yaml / image -> OUT.lsmap   the grid as the localization grid, nothing else
//
// Every output is published atomically (WriteFileAtomic, or the folder as
// one PublishedOutput); every error names the file.

#include <string>

#include "engine/core/status.h"
#include "maps/occupancy_grid.h"

namespace locstudio::batch {

// `to`: "", "map", "octomap" or "keyframes" ("" follows `out`'s extension).
// `grid`: the grid to export as a map (empty: the localization grid).
Status ExportLsmap(const std::string& in, const std::string& out, const std::string& to, const std::string& grid);

// `grid` (read from `source`) as a hybrid map with only a localization grid.
Status WriteGridAsLsmap(const OccupancyGrid& grid, const std::string& source, const std::string& out);

}  // namespace locstudio::batch
