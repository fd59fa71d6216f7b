#include "engine/mcl/free_space_sampler.h"

#include "engine/core/check.h"

namespace locstudio {

FreeSpaceSampler::FreeSpaceSampler(const OccupancyGrid& grid, int free_max)
    : origin_(grid.origin()), resolution_(grid.resolution()), width_(grid.width()) {
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const int v = grid.At(ix, iy);
      if (v >= 0 && v <= free_max)
        cells_.push_back(static_cast<std::uint32_t>(iy) * static_cast<std::uint32_t>(width_) +
                         static_cast<std::uint32_t>(ix));
    }
  }
}

Pose2 FreeSpaceSampler::Sample(Rng& rng) const {
  LS_CHECK(!cells_.empty()) << "FreeSpaceSampler::Sample on a grid without free cells";
  const auto k = cells_[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(cells_.size()) - 1))];
  const double gx = (static_cast<double>(k % static_cast<std::uint32_t>(width_)) + rng.Uniform()) * resolution_;
  const double gy = (static_cast<double>(k / static_cast<std::uint32_t>(width_)) + rng.Uniform()) * resolution_;
  const double yaw = rng.Uniform(-M_PI, M_PI);
  const Pose2 T_grid_base(gx, gy, yaw);
  return origin_ * T_grid_base;
}

}  // namespace locstudio
