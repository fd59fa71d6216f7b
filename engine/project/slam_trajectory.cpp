// map.build: slam — the seam (see slam_trajectory.h).

#include "engine/project/slam_trajectory.h"

namespace locstudio {

Expected<Trajectory> SlamTrajectory(const LogSource& /*log*/, const GridMapperConfig& /*mapping*/,
                                    const ProgressFn& /*progress*/) {
  return Unsupported(kSlamNotWiredMessage);
}

}  // namespace locstudio
