#include "engine/sim/people.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/rng.h"

namespace locstudio {

namespace {

constexpr int kSpawnTries = 1000;
constexpr int kDetourTries = 8;

// A person walking a polyline back and forth (ping-pong), offset sideways.
class PathWalker {
 public:
  PathWalker(const std::vector<Eigen::Vector2d>& path, double offset_m) : path_(path), offset_(offset_m) {
    cumulative_.push_back(0.0);
    for (std::size_t i = 1; i < path_.size(); ++i)
      cumulative_.push_back(cumulative_.back() + (path_[i] - path_[i - 1]).norm());
  }
  double length() const { return cumulative_.back(); }

  // Position after walking `d` metres from the path's start (d may exceed
  // the length: the walker turns around at each end).
  Eigen::Vector2d At(double d) const {
    const double len = length();
    if (len <= 0.0) return path_.front();
    d = std::fmod(d, 2 * len);
    if (d > len) d = 2 * len - d;
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), d);
    std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin(), 1)) - 1;
    i = std::min(i, path_.size() - 2);
    // Skip zero-length segments.
    while (i + 2 < path_.size() && cumulative_[i + 1] - cumulative_[i] <= 0.0) ++i;
    const Eigen::Vector2d seg = path_[i + 1] - path_[i];
    const double seg_len = seg.norm();
    if (seg_len <= 0.0) return path_[i];
    const Eigen::Vector2d dir = seg / seg_len;
    const Eigen::Vector2d normal(-dir.y(), dir.x());
    return path_[i] + dir * (d - cumulative_[i]) + normal * offset_;
  }

 private:
  const std::vector<Eigen::Vector2d>& path_;
  double offset_;
  std::vector<double> cumulative_;
};

Expected<Eigen::Vector2d> SpawnPoint(const PeopleGroup& g, const World& world, Rng& rng, const std::string& name) {
  for (int attempt = 0; attempt < kSpawnTries; ++attempt) {
    Eigen::Vector2d p;
    if (g.has_spawn_box) {
      p = {rng.Uniform(g.spawn_min.x(), g.spawn_max.x()), rng.Uniform(g.spawn_min.y(), g.spawn_max.y())};
    } else {
      const double r = g.spread_m * std::sqrt(rng.Uniform());
      const double a = rng.Uniform(-M_PI, M_PI);
      p = g.start + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    if (world.IsFree(p, g.radius_m)) return p;
  }
  return InvalidArgument(name + ": found no free spot of radius " + std::to_string(g.radius_m) +
                         " m to start a random walker (check spawn_box / start / spread)");
}

void WalkRandomly(const PeopleGroup& g, const World& world, double speed, Eigen::Vector2d p, Rng& rng,
                  PersonTrack& track, std::size_t steps) {
  double heading = rng.Uniform(-M_PI, M_PI);
  const double step_len = speed * track.step_s;
  const double turn_sigma = g.turn_sigma_rad * std::sqrt(track.step_s);
  track.positions.push_back(p);
  for (std::size_t k = 1; k < steps; ++k) {
    heading += rng.Gaussian(0.0, turn_sigma);
    Eigen::Vector2d next = p + step_len * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    for (int attempt = 0; attempt < kDetourTries && !world.IsFree(next, g.radius_m); ++attempt) {
      heading = rng.Uniform(-M_PI, M_PI);
      next = p + step_len * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    }
    if (world.IsFree(next, g.radius_m)) p = next;
    track.positions.push_back(p);
  }
}

}  // namespace

Eigen::Vector2d PersonTrack::PositionAt(double t_s) const {
  if (positions.empty()) return Eigen::Vector2d::Zero();
  const double u = std::max(0.0, t_s / step_s);
  const std::size_t k = static_cast<std::size_t>(u);
  if (k + 1 >= positions.size()) return positions.back();
  const double f = u - static_cast<double>(k);
  return positions[k] + f * (positions[k + 1] - positions[k]);
}

Expected<std::vector<PersonTrack>> SimulatePeople(const std::vector<PeopleGroup>& groups, const World& world,
                                                  double duration_s, double step_s, std::uint64_t seed) {
  Rng master(seed);
  std::vector<PersonTrack> tracks;
  const std::size_t steps = static_cast<std::size_t>(std::ceil(duration_s / step_s)) + 1;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const PeopleGroup& g = groups[gi];
    const std::string name = "people[" + std::to_string(gi) + "]";
    for (int i = 0; i < g.count; ++i) {
      Rng rng(master.Fork());
      PersonTrack track;
      track.id = static_cast<int>(tracks.size());
      track.group = static_cast<int>(gi);
      track.radius_m = g.radius_m;
      track.step_s = step_s;
      track.positions.reserve(steps);
      const double speed = std::max(0.0, g.speed_mps + rng.Gaussian(0.0, g.speed_sigma_mps));
      if (g.motion == "path") {
        const PathWalker walker(g.path, rng.Uniform(-g.lateral_spread_m, g.lateral_spread_m));
        const double phase = rng.Uniform(0.0, 2 * walker.length());
        for (std::size_t k = 0; k < steps; ++k) {
          track.positions.push_back(walker.At(phase + speed * static_cast<double>(k) * step_s));
        }
      } else {
        LS_ASSIGN_OR_RETURN(const Eigen::Vector2d start, SpawnPoint(g, world, rng, name));
        WalkRandomly(g, world, speed, start, rng, track, steps);
      }
      tracks.push_back(std::move(track));
    }
  }
  return tracks;
}

}  // namespace locstudio
