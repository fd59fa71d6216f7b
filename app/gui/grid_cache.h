#pragma once
// OccupancyGridCache: the two derived grids the window needs, rebuilt only
// when the MapDocument's version changes — the map as drawn (masked cells
// shown unknown when the mask is in use) and the immutable masked snapshot
// handed to run workers.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>

#include "engine/project/mask.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct OccupancyGridCache {
  std::uint64_t display_version = 0;
  std::optional<OccupancyGrid> masked_display;
  std::uint64_t snapshot_version = 0;
  std::shared_ptr<const OccupancyGrid> snapshot;

  const OccupancyGrid* Display(const OccupancyGrid& map, const OccupancyGrid& mask, std::uint64_t version) {
    if (version != display_version) {
      display_version = version;
      const auto& m = mask.cells();
      const bool used = std::any_of(m.begin(), m.end(), [](std::int8_t v) { return v >= 50; });
      if (used)
        masked_display = MaskedMap(map, mask);
      else
        masked_display.reset();
    }
    return masked_display ? &*masked_display : &map;
  }

  std::shared_ptr<const OccupancyGrid> Snapshot(const OccupancyGrid& map, const OccupancyGrid& mask,
                                                std::uint64_t version) {
    if (!snapshot || version != snapshot_version) {
      snapshot = std::make_shared<const OccupancyGrid>(MaskedMap(map, mask));
      snapshot_version = version;
    }
    return snapshot;
  }
};

}  // namespace locstudio
