#pragma once
// HybridMap: the map a localization pipeline runs on (section 4 of "A Study
// of Sensor-Fusion Mechanism for Mobile Robot Global Localization", Chen et
// al.; Fig. 2): occupancy grids that model the environment geometrically,
// plus a library of camera keyframes that models it in appearance. Beside
// them it carries an optional OctoMap, the user's annotations, and where
// the map came from. maps/lsmap_file.h stores it as one `.lsmap` file.
//
// Every coordinate is in the map frame, in metres and radians.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"
#include "maps/keyframe.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// The grid every localizer uses; a map without it is invalid.
inline constexpr char kLocalizationGrid[] = "localization";
// The cost map of the paper's Fig. 2 (optional).
inline constexpr char kCostGrid[] = "cost";

// A named area of the map ("loading dock", "glass wall").
struct MapRegion {
  std::string name;
  std::vector<Eigen::Vector2d> polygon_m;  // vertices in the map frame, in order; closed implicitly

  bool operator==(const MapRegion&) const = default;
};

struct MapAnnotations {
  std::vector<GroundTruthPoint> gt_points;  // pre-surveyed poses (x, y, yaw in the map frame)
  // Ignore-for-localization mask of the localization grid's geometry:
  // cells >= 50 are masked (engine/project/mask.h).
  std::optional<OccupancyGrid> mask;
  std::vector<MapRegion> regions;
};

// Where the map came from, so a report can say what it was built from.
struct MapProvenance {
  std::string source_log_path;    // as given to the builder
  std::string source_log_sha256;  // lowercase hex of the log's bytes (engine/core/sha256.h)
  std::string parameters;         // the builder's parameters as text (YAML)
  std::uint64_t seed = 0;         // the builder's Rng seed
  std::string program_version;    // version of the program that built the map
  // The trajectory the grid was built from when the builder estimated it
  // (build-map --poses slam): TUM text, one "t tx ty tz qx qy qz qw" line a
  // pose. Empty otherwise. Stored as the optional meta row
  // `slam_trajectory_tum`, so older files read as empty.
  std::string slam_trajectory_tum;

  bool operator==(const MapProvenance&) const = default;
};

struct HybridMap {
  // By name: kLocalizationGrid required, kCostGrid and others optional.
  std::map<std::string, OccupancyGrid> grids;
  std::vector<Keyframe> keyframes;
  // Bytes of an OctoMap binary tree (.bt file); opaque here. nullopt: none.
  std::optional<std::string> octomap_bt;
  MapAnnotations annotations;
  MapProvenance provenance;

  // nullptr when there is no grid of that name.
  const OccupancyGrid* Grid(std::string_view name) const;
  // The localization grid is present, grids are not empty, keyframe ids
  // unique and each keyframe valid, the mask has the localization grid's
  // size, regions have at least 3 vertices. The message names what is wrong.
  Status Validate() const;
};

}  // namespace locstudio
