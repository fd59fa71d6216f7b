#pragma once
// The seam of `map.build: slam` (engine/project/project.h): the poses a
// SLAM builder estimates from the log, over which Session::Open then builds
// the run map with the project's `mapping` section (BuildGridMap, as for
// `build: ground_truth`). The SLAM builder itself lives in engine/mapping;
// until it is wired here, SlamTrajectory is an Unsupported error that says
// how to make the map another way (build-map, then map.file).
//
// To wire it: implement SlamTrajectory in slam_trajectory.cpp by calling the
// builder (its config can come from a project section added beside
// `mapping`); Session::LoadMap (session.cpp, BuildMapFromSlam) needs no change.

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/sensors/sensor_stream.h"

namespace locstudio {

// The message of the unwired seam, for tests and the docs.
inline constexpr char kSlamNotWiredMessage[] =
    "map.build: slam needs the SLAM map builder, which this build does not include yet: run `locstudio-batch "
    "build-map LOG --poses slam --out MAP.lsmap` and name it in map.file";

// Poses of the robot's base in the map frame over the log, estimated by SLAM.
Expected<Trajectory> SlamTrajectory(const LogSource& log, const GridMapperConfig& mapping, const ProgressFn& progress);

}  // namespace locstudio
