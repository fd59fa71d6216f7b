#pragma once
// The sensor side of EMCL2 (R. Ueda's emcl2, "MCL with expansion resetting,
// version 2"; the MCL of the VACF paper, 000_4d1e2c34de3180f5.txt,
// Section 3.1 2)):
//  * likelihood field: each cell scores max(0, 1 - d / laser_likelihood_max_dist)
//    for its distance d to the nearest obstacle (emcl2's pyramid kernel,
//    normalized to 1 at obstacles; we use the Euclidean distance where
//    emcl2 uses the Chebyshev one); a scan's likelihood is the sum over its
//    valid beams (every scan_increment-th), off-map endpoints score 0;
//  * penetration: a beam "penetrates" when, walking from the laser in steps
//    of one cell, it meets an obstacle cell (score 1) and later an
//    open-space cell (score 0) before its measured range;
//  * wall conflict: the beams are walked in scan order (or reversed) and a
//    pose conflicts once consecutive penetrating beams span range_threshold
//    radians; a sensor reset then drags the pose back by the offset between
//    the run's measured endpoints and its wall hits, and turns it by the
//    angle between the two chords.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/mcl/particle_set.h"
#include "engine/mcl/scan_beams.h"
#include "maps/distance_field.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

class Emcl2ScanModel {
 public:
  Emcl2ScanModel(const OccupancyGrid& grid, double laser_likelihood_max_dist);

  // Returns the number of valid beams among the selected ones.
  std::size_t SetScan(const LaserScan& scan, double min_range_m, double max_range_m, int scan_increment);
  std::size_t valid_beams() const { return beams_.hit_count(); }
  // Valid beams / selected beams (emcl's "valid_pct").
  double valid_fraction() const;

  // Sum of the field over the valid beams' endpoints.
  double Likelihood(const Pose2& T_map_base) const;
  // Multiplies every particle's weight by its Likelihood(), in one pass.
  void Weigh(std::vector<PoseSample>* particles) const;
  // emcl2's wallConflict; may move *T_map_base when sensor_reset. Walks
  // few beams of a pose that does not conflict (see the .cpp); the verdict
  // and the sensor reset are WallConflictReference's.
  bool WallConflict(Pose2* T_map_base, double range_threshold_rad, bool sensor_reset, bool reverse) const;
  // The same, walked the plain way: every valid beam, every sample (the
  // reference the fast walk is tested against).
  bool WallConflictReference(Pose2* T_map_base, double range_threshold_rad, bool sensor_reset, bool reverse) const;
  // Field value at a map point.
  float Value(double x_m, double y_m) const;

 private:
  // A base pose in grid cells: position and the cos/sin of its grid yaw.
  struct GridPose {
    double x, y, c, s, yaw;
  };
  GridPose ToGrid(const Pose2& T_map_base) const;
  float CellValue(double gx, double gy) const {
    if (!(gx >= 0.0 && gy >= 0.0 && gx < width_ && gy < height_)) return 0.0f;
    return value_[static_cast<std::size_t>(static_cast<int>(gy)) * static_cast<std::size_t>(width_) +
                  static_cast<std::size_t>(static_cast<int>(gx))];
  }
  // One beam's walk in cell steps (all in cell units): origin, direction
  // (cos, sin), reading; out: whether it penetrates, and its first wall hit.
  struct RayWalk {
    double ox, oy, c, s, range;
    double d, hit_x, hit_y;
    bool hit, penetrating, done;
  };
  void Penetrating(RayWalk* rays, std::size_t count) const;
  // One WallConflict() call: the pose in cells, the laser origin, the
  // walking order and the run length that fires (0: none can).
  struct ConflictWalk {
    GridPose g;
    double ox = 0.0, oy = 0.0;
    bool reverse = false;
    std::size_t n = 0, need = 0;
    std::size_t beam_of(std::size_t pos) const { return reverse ? n - 1 - pos : pos; }
  };
  ConflictWalk StartWalk(const Pose2& T_map_base, double range_threshold_rad, bool reverse) const;
  // Walks the walking positions given, side by side, into walk_state_ and
  // walk_hits_.
  void WalkPositions(const ConflictWalk& w, const std::size_t* positions, std::size_t count) const;
  // Walks the positions of [lo, hi] not walked yet.
  void WalkRange(const ConflictWalk& w, std::size_t lo, std::size_t hi) const;
  // For a penetrating sampled position s: whether a run of need
  // penetrating positions through s fires, and its first and last position.
  bool RunThrough(const ConflictWalk& w, std::size_t s, std::size_t* first, std::size_t* last) const;
  // emcl2's sensor reset of *T for the penetrating run from walking position
  // first_pos (valid beam first_beam) to last_pos (last_beam).
  void Reset(const GridPose& g, double ox, double oy, std::size_t first_beam, std::size_t last_beam,
             std::size_t first_pos, std::size_t last_pos, Pose2* T) const;

  DistanceField field_;       // clamped well beyond the kernel, for skipping
  std::vector<float> value_;  // per cell
  // Per cell, for the ray walk: [2i] how many following samples cannot be
  // in a wall (255: this is a wall cell, value > 0.99); [2i+1] after a hit,
  // the step to the next sample that could be open (0: this one is, value 0).
  std::vector<std::uint8_t> walk_;
  Pose2 origin_;
  double origin_cos_ = 1.0, origin_sin_ = 0.0;
  double resolution_ = 0.05;
  double inv_resolution_ = 20.0;
  int width_ = 0, height_ = 0;
  ScanBeams beams_;
  std::vector<double> valid_x_, valid_y_;      // valid endpoints in the base frame, cell units
  std::vector<std::size_t> valid_index_;       // selected-beam index of each valid beam
  std::vector<double> valid_cos_, valid_sin_;  // of each valid beam's bearing
  // Likelihood(): the field with a one-cell zero border, the valid
  // endpoints as floats padded to a multiple of 8, and their cells.
  std::vector<float> table_;
  std::vector<float> end_x_, end_y_;
  mutable std::vector<std::int32_t> index_;
  // WallConflict(): per walking position, whether its beam was walked and
  // penetrates, and its wall hit (cells).
  mutable std::vector<std::uint8_t> walk_state_;
  mutable std::vector<double> walk_hits_;
  mutable std::vector<std::size_t> walk_batch_;
};

}  // namespace locstudio
