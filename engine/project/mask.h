#pragma once
// The ignore-for-localization mask of a project: a grid of the map's
// geometry whose occupied cells (>= 50) a localizer must not use. The
// studio paints it and saves it beside the project as `mask.yaml` +
// `mask.pgm` (map_server format); every run of the project, in the studio
// and in the batch tool, sees the map with the masked cells set to unknown.

#include <cstddef>
#include <string>

#include "engine/core/status.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

inline constexpr char kMaskFile[] = "mask.yaml";

// A mask of `map`'s geometry with no cell masked.
OccupancyGrid EmptyMask(const OccupancyGrid& map);

// Reads a mask written by WriteMask (or any map_server map) for `map`: only
// masked (>= 50) / not masked matters. An error names the file when it is
// malformed or its size, resolution or origin differ from the map's.
Expected<OccupancyGrid> ReadMask(const std::string& yaml_path, const OccupancyGrid& map);

// Writes the mask as map_server YAML + PGM (mask.pgm beside the YAML), atomically.
Status WriteMask(const std::string& yaml_path, const OccupancyGrid& mask);

std::size_t MaskedCellCount(const OccupancyGrid& mask);

// The map a localizer sees: cells under the mask become unknown. A mask of
// another geometry (a programming error) is a CHECK failure.
OccupancyGrid MaskedMap(const OccupancyGrid& map, const OccupancyGrid& mask);

}  // namespace locstudio
