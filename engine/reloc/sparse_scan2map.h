#pragma once
// The sparse Scan2Map score of Li et al., global relocalization from a
// hybrid grid/keyframe map, Sec. 6.2 (Eq. 4, Fig. 6): the likelihood of a
// laser scan at a candidate pose, p(z | x, m) ~ sum over the checked beams
// k of p(m_hit(k)) for the endpoint cells m_hit(k) that are occupied.
//
// Which beams are checked (the paper's "continuous obstacle assumption"):
// beams at an interval of `beam_interval` (s_LiDAR) until one hits an
// occupied cell; from there every beam, densely, while they hit; at the
// first that does not, back to the interval from that beam on. So an
// obstacle the scan agrees with is counted whole, open space sparsely.
//
// Choices (the paper is silent):
//  - p(m_hit): the cell's occupancy value / 100 when it is at least
//    `occupied_min` (a trinary map's occupied cells count 1), else the beam
//    does not hit;
//  - a beam without a return (r <= range_min, r >= range_max, not finite)
//    or whose endpoint falls outside the map does not hit;
//  - `hit_radius_cells`: an endpoint also hits when an occupied cell lies
//    within that many cells (Chebyshev), the best such cell's value
//    counting (0: the endpoint's cell alone, as the paper writes it); this
//    absorbs the range noise and the map's rasterization at candidate
//    poses that are a cell or two off.
// The score is also given per checked beam (`mean`), which compares poses
// whose scans see different amounts of wall.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct SparseScan2MapConfig {
  int beam_interval = 8;     // s_LiDAR: beams between two checks in open space
  int occupied_min = 65;     // cell values >= this are occupied
  int hit_radius_cells = 1;  // an occupied cell this close to the endpoint is a hit

  static const FieldTable<SparseScan2MapConfig>& Fields();
  Status Validate() const;
};

struct Scan2MapScore {
  double score = 0.0;       // Eq. 4: the sum of p(m_hit) over the hits
  std::size_t checked = 0;  // beams checked
  std::size_t hits = 0;     // checked beams that hit an occupied cell
  std::size_t beams = 0;    // beams in the scan
  double mean() const { return checked > 0 ? score / static_cast<double>(checked) : 0.0; }
};

// The score of `scan` with the base at `T_map_base` (the laser at
// T_map_base * scan.T_base_laser).
Scan2MapScore SparseScan2MapScore(const LaserScan& scan, const Pose2& T_map_base, const OccupancyGrid& map,
                                  const SparseScan2MapConfig& config);

// One scan's beam endpoints in the laser frame, computed once to score the
// same scan at many poses (the relocalization's LiDAR search): the same
// score as above, bit for bit, without the beams' trigonometry per pose.
struct ScanEndpoints {
  Pose2 T_base_laser;
  std::vector<Eigen::Vector2d> p_laser;  // one per beam; (0, 0) for a beam without a return
  std::vector<bool> has_return;          // in (range_min, range_max) and finite
};
ScanEndpoints ScanEndpointsOf(const LaserScan& scan);
Scan2MapScore SparseScan2MapScore(const ScanEndpoints& scan, const Pose2& T_map_base, const OccupancyGrid& map,
                                  const SparseScan2MapConfig& config);

}  // namespace locstudio
