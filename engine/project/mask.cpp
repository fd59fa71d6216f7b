// The ignore-for-localization mask: read, written and applied.

#include "engine/project/mask.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/core/check.h"
#include "engine/io/map_server.h"

namespace locstudio {

namespace {

bool SameGeometry(const OccupancyGrid& a, const OccupancyGrid& b) {
  constexpr double kTolM = 1e-6;
  return a.width() == b.width() && a.height() == b.height() && std::abs(a.resolution() - b.resolution()) < 1e-9 &&
         std::abs(a.origin().x() - b.origin().x()) < kTolM && std::abs(a.origin().y() - b.origin().y()) < kTolM &&
         std::abs(a.origin().yaw() - b.origin().yaw()) < 1e-9;
}

std::string GeometryText(const OccupancyGrid& g) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d x %d cells at %g m, origin (%g, %g)", g.width(), g.height(), g.resolution(),
                g.origin().x(), g.origin().y());
  return buf;
}

}  // namespace

OccupancyGrid EmptyMask(const OccupancyGrid& map) {
  return OccupancyGrid(map.width(), map.height(), map.resolution(), map.origin(), OccupancyGrid::kFree);
}

Expected<OccupancyGrid> ReadMask(const std::string& yaml_path, const OccupancyGrid& map) {
  LS_ASSIGN_OR_RETURN(OccupancyGrid read, ReadMapServerMap(yaml_path));
  if (!SameGeometry(read, map)) {
    return InvalidArgument(yaml_path + ": the mask is " + GeometryText(read) + ", the map " + GeometryText(map) +
                           "; paint the mask again on this map (or remove the file)");
  }
  OccupancyGrid mask = EmptyMask(map);
  auto& cells = mask.mutable_cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    cells[i] = read.cells()[i] >= 50 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  }
  return mask;
}

Status WriteMask(const std::string& yaml_path, const OccupancyGrid& mask) {
  MapServerMetadata meta;
  meta.image = std::filesystem::path(yaml_path).stem().string() + ".pgm";
  meta.resolution_m = mask.resolution();
  meta.origin = mask.origin();
  return WriteMapServerMap(yaml_path, mask, meta);
}

std::size_t MaskedCellCount(const OccupancyGrid& mask) {
  std::size_t n = 0;
  for (std::int8_t v : mask.cells()) n += v >= 50 ? 1 : 0;
  return n;
}

OccupancyGrid MaskedMap(const OccupancyGrid& map, const OccupancyGrid& mask) {
  LS_CHECK(SameGeometry(map, mask)) << "a mask of another geometry: " << GeometryText(mask) << " on "
                                    << GeometryText(map);
  OccupancyGrid out = map;
  auto& cells = out.mutable_cells();
  const auto& m = mask.cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (m[i] >= 50) cells[i] = OccupancyGrid::kUnknown;
  }
  return out;
}

}  // namespace locstudio
