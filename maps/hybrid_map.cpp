#include "maps/hybrid_map.h"

#include <set>

namespace locstudio {

const OccupancyGrid* HybridMap::Grid(std::string_view name) const {
  const auto it = grids.find(std::string(name));
  return it == grids.end() ? nullptr : &it->second;
}

Status HybridMap::Validate() const {
  const OccupancyGrid* localization = Grid(kLocalizationGrid);
  if (localization == nullptr) return InvalidArgument(std::string("no \"") + kLocalizationGrid + "\" grid");
  for (const auto& [name, grid] : grids) {
    if (name.empty()) return InvalidArgument("a grid has an empty name");
    if (grid.empty()) return InvalidArgument("grid \"" + name + "\" is empty");
  }
  std::set<std::int64_t> ids;
  for (const Keyframe& k : keyframes) {
    if (!ids.insert(k.id).second) return InvalidArgument("keyframe id " + std::to_string(k.id) + " appears twice");
    LS_RETURN_IF_ERROR(k.Validate());
  }
  if (const auto& mask = annotations.mask;
      mask && (mask->width() != localization->width() || mask->height() != localization->height())) {
    return InvalidArgument("mask is " + std::to_string(mask->width()) + " x " + std::to_string(mask->height()) +
                           " cells, the localization grid " + std::to_string(localization->width()) + " x " +
                           std::to_string(localization->height()));
  }
  for (const MapRegion& r : annotations.regions) {
    if (r.polygon_m.size() < 3) {
      return InvalidArgument("region \"" + r.name + "\" has " + std::to_string(r.polygon_m.size()) +
                             " vertices, expected at least 3");
    }
  }
  return Status::Ok();
}

}  // namespace locstudio
