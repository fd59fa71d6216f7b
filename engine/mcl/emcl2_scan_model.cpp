#include "engine/mcl/emcl2_scan_model.h"

#include "engine/mcl/endpoint_cells.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {
// The distance field behind the ray walk's skipping is clamped this far out
// (in cells; skips are stored in a byte).
constexpr double kSkipCapCells = 250.0;
constexpr std::uint8_t kWallCode = 255;  // walk_: a wall cell (value > 0.99)
constexpr std::uint8_t kOpenStep = 0;    // walk_ after a hit: an open cell (value 0)
// A cell's distance value is exact at its centre; a point anywhere in the
// cell is within sqrt(1/2) cell of it, so the walk keeps this margin.
constexpr double kCellSlack = 1.5;
constexpr std::size_t kLanes = kEndpointLanes;
constexpr std::size_t kRaysAtOnce = 8;  // rays walked side by side
// walk_state_ per walking position.
constexpr std::uint8_t kNotWalked = 0;
constexpr std::uint8_t kClear = 1;
constexpr std::uint8_t kPenetrates = 2;
}  // namespace

Emcl2ScanModel::Emcl2ScanModel(const OccupancyGrid& grid, double max_dist)
    : field_(grid, std::max(max_dist, kSkipCapCells * grid.resolution())),
      origin_(grid.origin()),
      origin_cos_(std::cos(grid.origin().yaw())),
      origin_sin_(std::sin(grid.origin().yaw())),
      resolution_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()),
      width_(grid.width()),
      height_(grid.height()) {
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  value_.resize(n);
  walk_.resize(2 * n);
  const auto stride = static_cast<std::size_t>(width_) + 2;
  table_.assign(stride * (static_cast<std::size_t>(height_) + 2), 0.0f);  // border cells score 0
  // In cells: a sample is a wall sample only when its cell centre is closer
  // than wall_cells to an obstacle, and open only when it is open_cells or
  // more away. The distance to the nearest obstacle changes by at most one
  // cell per step along a ray, plus the slack of reading it at cell centres.
  const double wall_cells = 0.01 * max_dist * inv_resolution_;
  const double open_cells = max_dist * inv_resolution_;
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const double dist_m = static_cast<double>(field_.AtCell(ix, iy));
      const std::size_t i =
          static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
      const float v = static_cast<float>(std::max(0.0, 1.0 - std::min(dist_m, max_dist) / max_dist));
      value_[i] = v;
      table_[(static_cast<std::size_t>(iy) + 1) * stride + static_cast<std::size_t>(ix) + 1] = v;
      const double dist = dist_m * inv_resolution_;  // <= kSkipCapCells unless the kernel is wider
      const double before = std::floor(std::min(dist, kSkipCapCells) - kCellSlack - wall_cells - 1e-9);
      const double after = dist >= kSkipCapCells ? 1.0 : std::ceil(open_cells - dist - kCellSlack);
      walk_[2 * i] = v > 0.99f ? kWallCode : static_cast<std::uint8_t>(std::clamp(before, 0.0, 250.0));
      walk_[2 * i + 1] = v == 0.0f ? kOpenStep : static_cast<std::uint8_t>(std::clamp(after, 1.0, 250.0));
    }
  }
}

std::size_t Emcl2ScanModel::SetScan(const LaserScan& scan, double min_range_m, double max_range_m, int scan_increment) {
  beams_.Prepare(scan, min_range_m, max_range_m, /*max_beams=*/0, scan_increment);
  valid_x_.clear();
  valid_y_.clear();
  valid_index_.clear();
  valid_cos_.clear();
  valid_sin_.clear();
  for (std::size_t b = 0; b < beams_.size(); ++b) {
    if (!beams_.hit()[b]) continue;
    valid_x_.push_back(beams_.end_x()[b] * inv_resolution_);
    valid_y_.push_back(beams_.end_y()[b] * inv_resolution_);
    valid_index_.push_back(b);
    valid_cos_.push_back(std::cos(beams_.bearing()[b]));
    valid_sin_.push_back(std::sin(beams_.bearing()[b]));
  }
  end_x_.assign(valid_x_.begin(), valid_x_.end());
  end_y_.assign(valid_y_.begin(), valid_y_.end());
  while (end_x_.size() % kLanes != 0) {  // padding, never summed
    end_x_.push_back(0.0f);
    end_y_.push_back(0.0f);
  }
  index_.resize(end_x_.size());
  return valid_x_.size();
}

double Emcl2ScanModel::valid_fraction() const {
  return beams_.size() == 0 ? 0.0 : static_cast<double>(beams_.hit_count()) / static_cast<double>(beams_.size());
}

Emcl2ScanModel::GridPose Emcl2ScanModel::ToGrid(const Pose2& T) const {
  const double rx = T.x() - origin_.x(), ry = T.y() - origin_.y();
  GridPose g;
  g.x = (origin_cos_ * rx + origin_sin_ * ry) * inv_resolution_;
  g.y = (-origin_sin_ * rx + origin_cos_ * ry) * inv_resolution_;
  g.yaw = T.yaw() - origin_.yaw();
  g.c = std::cos(g.yaw);
  g.s = std::sin(g.yaw);
  return g;
}

float Emcl2ScanModel::Value(double x, double y) const {
  const GridPose g = ToGrid(Pose2(x, y, 0.0));
  return CellValue(g.x, g.y);
}

double Emcl2ScanModel::Likelihood(const Pose2& T) const {
  // As LikelihoodFieldModel: the endpoints' cells (EndpointCells), then the
  // table's values there (its border scores 0), summed.
  const GridPose g = ToGrid(T);
  const auto px = static_cast<float>(g.x + 1.0), py = static_cast<float>(g.y + 1.0);
  const auto c = static_cast<float>(g.c), s = static_cast<float>(g.s);
  std::int32_t* index = index_.data();
  EndpointCells(px, py, c, s, width_, height_, end_x_.data(), end_y_.data(), end_x_.size(), index);
  const float* table = table_.data();
  const std::size_t n = valid_x_.size();
  float sum = 0.0f;
  for (std::size_t b = 0; b < n; ++b) sum += table[index[b]];
  return static_cast<double>(sum);
}

void Emcl2ScanModel::Weigh(std::vector<PoseSample>* particles) const {
  for (auto& p : *particles) p.weight *= Likelihood(p.pose);
}

void Emcl2ScanModel::Penetrating(RayWalk* rays, std::size_t count) const {
  // emcl2: from one cell out to the reading, in steps of one cell; the
  // first sample in a wall cell is the hit, a later sample in an open cell
  // (or off the map) means the beam went through. Samples that cannot be
  // either are skipped (see walk_). Off-map samples read as open: the map
  // is convex, so when a skip after the hit lands off the map the walk
  // redoes the skipped samples one by one. The rays are walked side by side
  // so that their cell reads, each depending on the previous one of the
  // same ray, overlap.
  const auto on_map = [this](double x, double y) { return x >= 0.0 && y >= 0.0 && x < width_ && y < height_; };
  const auto cell = [this](double x, double y) {
    return 2 * (static_cast<std::size_t>(static_cast<int>(y)) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(static_cast<int>(x)));
  };
  std::size_t active = 0;
  for (std::size_t j = 0; j < count; ++j) {
    RayWalk& r = rays[j];
    r.d = 1.0;
    r.hit = false;
    r.hit_x = r.hit_y = 0.0;
    r.penetrating = false;
    r.done = !(r.d < r.range);
    if (!r.done) ++active;
  }
  while (active > 0) {
    for (std::size_t j = 0; j < count; ++j) {
      RayWalk& r = rays[j];
      if (r.done) continue;
      const double x = r.ox + r.d * r.c, y = r.oy + r.d * r.s;
      if (!r.hit) {
        if (!on_map(x, y)) {
          r.d += 1.0;
        } else {
          const std::uint8_t skip = walk_[cell(x, y)];
          if (skip == kWallCode) {
            r.hit = true;
            r.hit_x = x;
            r.hit_y = y;
            r.d += 1.0;
          } else {
            r.d += 1.0 + static_cast<double>(skip);
          }
        }
      } else if (!on_map(x, y)) {
        r.penetrating = true;  // off the map behind the wall
      } else {
        const std::uint8_t step = walk_[cell(x, y) + 1];
        if (step == kOpenStep) {
          r.penetrating = true;  // open space behind the wall
        } else if (step > 1 && !on_map(r.ox + (r.d + step) * r.c, r.oy + (r.d + step) * r.s)) {
          r.d += 1.0;
        } else {
          r.d += static_cast<double>(step);
        }
      }
      if (r.penetrating || !(r.d < r.range)) {
        r.done = true;
        --active;
      }
    }
  }
}

void Emcl2ScanModel::Reset(const GridPose& g, double ox, double oy, std::size_t first_beam, std::size_t last_beam,
                           std::size_t first_pos, std::size_t last_pos, Pose2* T) const {
  // emcl2's sensorReset: shift the pose by the mean hit - mean endpoint of
  // the run's first and last beam, turn it by the angle between the hit
  // chord and the endpoint chord.
  const std::size_t b1 = valid_index_[first_beam], b2 = valid_index_[last_beam];
  const double r1 = beams_.range()[b1] * inv_resolution_, r2 = beams_.range()[b2] * inv_resolution_;
  const double a1 = g.yaw + beams_.bearing()[b1], a2 = g.yaw + beams_.bearing()[b2];
  const double hx1 = walk_hits_[2 * first_pos], hy1 = walk_hits_[2 * first_pos + 1];
  const double hx2 = walk_hits_[2 * last_pos], hy2 = walk_hits_[2 * last_pos + 1];
  const double p1x = ox + r1 * std::cos(a1), p1y = oy + r1 * std::sin(a1);
  const double p2x = ox + r2 * std::cos(a2), p2y = oy + r2 * std::sin(a2);
  const double dgx = 0.5 * (hx1 + hx2) - 0.5 * (p1x + p2x);
  const double dgy = 0.5 * (hy1 + hy2) - 0.5 * (p1y + p2y);
  const double dtheta = std::atan2(p2y - p1y, p2x - p1x) - std::atan2(hy2 - hy1, hx2 - hx1);
  // Grid-cell shift back to metres in the map frame.
  const double dx = (origin_cos_ * dgx - origin_sin_ * dgy) * resolution_;
  const double dy = (origin_sin_ * dgx + origin_cos_ * dgy) * resolution_;
  *T = Pose2(T->x() + dx, T->y() + dy, T->yaw() - dtheta);
}

Emcl2ScanModel::ConflictWalk Emcl2ScanModel::StartWalk(const Pose2& T, double range_threshold, bool reverse) const {
  ConflictWalk w;
  w.g = ToGrid(T);
  const double lox = beams_.origin_x() * inv_resolution_, loy = beams_.origin_y() * inv_resolution_;
  w.ox = w.g.x + w.g.c * lox - w.g.s * loy;
  w.oy = w.g.y + w.g.s * lox + w.g.c * loy;
  w.reverse = reverse;
  w.n = valid_index_.size();
  // The fewest consecutive beams that span range_threshold (0: more than the scan).
  const double span_per_beam = std::abs(beams_.angle_increment()) * beams_.stride();
  w.need = 1;
  while (static_cast<double>(w.need) * span_per_beam < range_threshold) {
    if (++w.need > w.n) break;
  }
  if (w.need > w.n) w.need = 0;
  return w;
}

void Emcl2ScanModel::WalkPositions(const ConflictWalk& w, const std::size_t* positions, std::size_t count) const {
  RayWalk rays[kRaysAtOnce];
  for (std::size_t first = 0; first < count; first += kRaysAtOnce) {
    const std::size_t batch = std::min(kRaysAtOnce, count - first);
    for (std::size_t j = 0; j < batch; ++j) {
      const std::size_t kb = w.beam_of(positions[first + j]);
      RayWalk& r = rays[j];
      r.ox = w.ox;
      r.oy = w.oy;
      r.range = beams_.range()[valid_index_[kb]] * inv_resolution_;
      r.c = w.g.c * valid_cos_[kb] - w.g.s * valid_sin_[kb];
      r.s = w.g.s * valid_cos_[kb] + w.g.c * valid_sin_[kb];
    }
    Penetrating(rays, batch);
    for (std::size_t j = 0; j < batch; ++j) {
      const std::size_t pos = positions[first + j];
      walk_state_[pos] = rays[j].penetrating ? kPenetrates : kClear;
      walk_hits_[2 * pos] = rays[j].hit_x;
      walk_hits_[2 * pos + 1] = rays[j].hit_y;
    }
  }
}

void Emcl2ScanModel::WalkRange(const ConflictWalk& w, std::size_t lo, std::size_t hi) const {
  walk_batch_.clear();
  for (std::size_t pos = lo; pos <= hi; ++pos) {
    if (walk_state_[pos] == kNotWalked) walk_batch_.push_back(pos);
  }
  WalkPositions(w, walk_batch_.data(), walk_batch_.size());
}

bool Emcl2ScanModel::RunThrough(const ConflictWalk& w, std::size_t s, std::size_t* first, std::size_t* last) const {
  // A run through s that fires starts at most need - 1 positions before it:
  // walk those, find where the penetrating stretch through s starts, then
  // walk the positions the run needs after s.
  const std::size_t lo = s + 1 - w.need;  // s >= need - 1
  if (lo < s) WalkRange(w, lo, s - 1);
  std::size_t a = s;
  while (a > lo && walk_state_[a - 1] == kPenetrates) --a;
  const std::size_t k = a + w.need - 1;  // the run from a fires at k
  if (k >= w.n) return false;
  if (k > s) WalkRange(w, s + 1, k);
  for (std::size_t i = s + 1; i <= k; ++i) {
    if (walk_state_[i] != kPenetrates) return false;
  }
  *first = a;
  *last = k;
  return true;
}

bool Emcl2ScanModel::WallConflict(Pose2* T, double range_threshold, bool sensor_reset, bool reverse) const {
  // emcl2 walks the beams in order and fires at the first beam that ends a
  // run of `need` consecutive penetrating beams (need * span_per_beam >=
  // range_threshold). Every such run covers one of the positions need - 1,
  // 2 need - 1, ... of the walking order, so those are walked first, in
  // batches side by side, and each batch's runs are looked at before the
  // next is walked, so that a conflicting particle stops early; only around
  // a penetrating one are its neighbours walked (RunThrough). The first
  // sampled position that completes a run gives emcl2's firing beam (a run
  // through an earlier sample would end earlier), so verdict and sensor
  // reset are emcl2's (WallConflictReference), with about 1 / need of the
  // walks for a particle that does not conflict.
  const ConflictWalk w = StartWalk(*T, range_threshold, reverse);
  if (w.need == 0) return false;  // a run longer than the scan
  walk_state_.assign(w.n, kNotWalked);
  walk_hits_.resize(2 * w.n);
  std::size_t sampled[kRaysAtOnce];
  for (std::size_t start = w.need - 1; start < w.n; start += w.need * kRaysAtOnce) {
    std::size_t count = 0;
    for (std::size_t pos = start; pos < w.n && count < kRaysAtOnce; pos += w.need) sampled[count++] = pos;
    WalkPositions(w, sampled, count);
    for (std::size_t j = 0; j < count; ++j) {
      std::size_t first = 0, last = 0;
      if (walk_state_[sampled[j]] != kPenetrates || !RunThrough(w, sampled[j], &first, &last)) continue;
      if (sensor_reset) Reset(w.g, w.ox, w.oy, w.beam_of(first), w.beam_of(last), first, last, T);
      return true;
    }
  }
  return false;
}

bool Emcl2ScanModel::WallConflictReference(Pose2* T, double range_threshold, bool sensor_reset, bool reverse) const {
  // emcl2's Particle::wallConflict, isPenetrating and sensorReset as they
  // are written, in map metres: every valid beam in walking order, each
  // walked from the laser in steps of one cell to its reading; the first
  // sample on a wall cell (field > 0.99) is the hit, a later one in the open
  // (field 0, or off the map) makes the beam penetrate. A run of
  // penetrating beams that spans range_threshold fires; the sensor reset
  // shifts the pose by the mean of the run's first and last wall hits minus
  // the mean of their endpoints and turns it by the angle between the
  // endpoint chord and the hit chord.
  const double c = std::cos(T->yaw()), s = std::sin(T->yaw());
  const double lx = T->x() + c * beams_.origin_x() - s * beams_.origin_y();
  const double ly = T->y() + s * beams_.origin_x() + c * beams_.origin_y();
  const double span_per_beam = std::abs(beams_.angle_increment()) * beams_.stride();
  const std::size_t n = valid_index_.size();
  int run = 0;
  double r1 = 0.0, a1 = 0.0, h1x = 0.0, h1y = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t b = valid_index_[reverse ? n - 1 - k : k];
    const double range = beams_.range()[b];
    const double a = T->yaw() + beams_.bearing()[b];
    bool hit = false, penetrating = false;
    double hx = 0.0, hy = 0.0;
    for (double d = 1.0; d < range / resolution_ && !penetrating; d += 1.0) {  // d in cells
      const double x = lx + d * resolution_ * std::cos(a), y = ly + d * resolution_ * std::sin(a);
      const float v = Value(x, y);
      if (!hit && v > 0.99f) {
        hit = true;
        hx = x;
        hy = y;
      } else if (hit && v == 0.0f) {
        penetrating = true;
      }
    }
    run = penetrating ? run + 1 : 0;
    if (penetrating && run == 1) {
      r1 = range;
      a1 = a;
      h1x = hx;
      h1y = hy;
    }
    if (run == 0 || static_cast<double>(run) * span_per_beam < range_threshold) continue;
    if (sensor_reset) {
      const double p1x = lx + r1 * std::cos(a1), p1y = ly + r1 * std::sin(a1);
      const double p2x = lx + range * std::cos(a), p2y = ly + range * std::sin(a);
      const double dtheta = std::atan2(p2y - p1y, p2x - p1x) - std::atan2(hy - h1y, hx - h1x);
      *T = Pose2(T->x() + 0.5 * (h1x + hx) - 0.5 * (p1x + p2x), T->y() + 0.5 * (h1y + hy) - 0.5 * (p1y + p2y),
                 T->yaw() - dtheta);
    }
    return true;
  }
  return false;
}

}  // namespace locstudio
