#pragma once
// The map-change layer: cells of the map that the scans consistently
// contradict. The VACF paper's dynamic corridors differ from the map they
// were mapped in ("whether the door is open or closed, changes in static
// obstacles, and dynamic objects", Sec. 4); this finds the lasting ones.
//
// For each scan at a known pose of the base (the ground truth, or a run's
// estimate), each beam with a return (range_min < r < range_max) adds
// observations to the map's cells:
//  1. its endpoint's cell: when the map has it free and no mapped obstacle
//     lies within `match_radius` of the endpoint, a disagreement
//     ("appeared": an obstacle the map lacks, e.g. a closed door, a moved
//     box, a person); otherwise an agreement;
//  2. every mapped-occupied cell within `match_radius` of the endpoint: an
//     agreement (the beam found the obstacle the map has there, up to the
//     map's blur and the range noise);
//  3. every cell the beam crosses up to `match_radius` short of its
//     endpoint: a mapped-occupied one is a disagreement ("vanished": the
//     beam went through an obstacle of the map, e.g. an opened door, a
//     removed box; a beam less than half a cell inside the cell, clipping
//     its corner, or one running along the mapped surface there, at less
//     than `min_incidence` to it, counts for nothing: a wall rasterized a
//     little thicker than it is lets far grazing beams through its edge),
//     a free one an agreement.
// Unknown cells are never observed. A cell is a change when it has at least
// `min_observations` observations and at least `ratio` of them disagree:
// a person walking by is seen in a cell for a few scans and passed through
// in the others, so it never gets there.
//
// Choices (the paper gives no change detector): beams without a return
// (range_max) add nothing, since a missing echo (glass, black surfaces) is
// no evidence that the space is empty; "within match_radius" is a square
// of cells (Chebyshev distance), which the map's cell size bounds anyway.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct MapChangeConfig {
  double ratio = 0.6;               // share of a cell's observations that must disagree with the map
  int min_observations = 10;        // observations a cell needs before it can be a change
  double match_radius_m = 0.15;     // an endpoint this close to a mapped obstacle agrees with the map
  double min_incidence_deg = 20.0;  // beams crossing a mapped surface at a shallower angle do not count as passing
  int scan_stride = 1;              // use every n-th scan
  int beam_stride = 1;              // use every n-th beam of a scan
  int free_max = 25;                // map cell values <= this are free
  int occupied_min = 65;            // map cell values >= this are occupied

  static const FieldTable<MapChangeConfig>& Fields();
  Status Validate() const;
};

enum class MapChangeKind : std::uint8_t {
  kAppeared,  // free in the map, the scans end there
  kVanished,  // occupied in the map, the scans pass through
};

struct MapChangeCell {
  int ix = 0, iy = 0;  // the map grid's cell
  MapChangeKind kind = MapChangeKind::kAppeared;
  std::uint32_t observations = 0;
  std::uint32_t disagreements = 0;
  double ratio() const { return observations > 0 ? static_cast<double>(disagreements) / observations : 0.0; }
};

struct MapChange {
  // The map grid's geometry (the cells index it).
  int width = 0, height = 0;
  double resolution_m = 0.05;
  Pose2 origin;
  std::vector<MapChangeCell> cells;  // the changed cells, sorted by (iy, ix)
  std::size_t scans = 0;             // scans used
  std::size_t observed_cells = 0;    // cells with at least min_observations observations
  std::size_t appeared = 0, vanished = 0;

  Eigen::Vector2d CellCenter(const MapChangeCell& c) const;
};

class MapChangeDetector {
 public:
  // `map` must outlive the detector.
  MapChangeDetector(const OccupancyGrid& map, const MapChangeConfig& config);

  // One scan with the base at T_map_base (steps 1-3 above).
  void AddScan(const LaserScan& scan, const Pose2& T_map_base);
  MapChange Result() const;

 private:
  void AddBeam(const Eigen::Vector2d& laser_map, const Eigen::Vector2d& end_map, double range_m);
  bool Free(int ix, int iy) const { return map_.At(ix, iy) >= 0 && map_.At(ix, iy) <= config_.free_max; }
  bool Occupied(int ix, int iy) const { return map_.At(ix, iy) >= config_.occupied_min; }
  // The beam (unit direction, grid frame) runs along the mapped surface at
  // (ix, iy): the occupied cells around it spread along a line within
  // min_incidence of the beam.
  bool Grazing(int ix, int iy, const Eigen::Vector2d& direction) const;
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(map_.width()) + static_cast<std::size_t>(ix);
  }

  const OccupancyGrid& map_;
  MapChangeConfig config_;
  int radius_cells_ = 3;
  std::vector<std::uint8_t> near_occupied_;  // a mapped obstacle within radius_cells_ (Chebyshev)
  std::vector<std::uint32_t> observations_;
  std::vector<std::uint32_t> disagreements_;
  std::size_t scans_seen_ = 0;
  std::size_t scans_used_ = 0;
};

// Every scan of `stream` at the base pose `poses` gives at its stamp
// (interpolated; scans outside the poses' time span are skipped).
Expected<MapChange> DetectMapChanges(SensorStream& stream, const OccupancyGrid& map, const Trajectory& poses,
                                     const MapChangeConfig& config);

}  // namespace locstudio
