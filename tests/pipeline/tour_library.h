#pragma once
// The keyframe library of a simulated mapping tour, for the relocalization
// tests: `tour` driven over all its waypoints (however long that takes),
// its camera frames made keyframes at the ground truth's poses with the
// default KeyframeBuilderConfig, beside the world's grid.

#include <gtest/gtest.h>

#include <memory>

#include "engine/io/format.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/keyframe_builder.h"
#include "maps/hybrid_map.h"

namespace locstudio::testing {

inline std::shared_ptr<const HybridMap> TourLibrary(Scenario tour) {
  tour.settings.duration_s = RobotMotion::Plan(tour).PathEndTime() + 1.0;
  auto sim = Simulate(tour);
  EXPECT_TRUE(sim.ok()) << sim.status().ToString();
  if (!sim.ok()) return nullptr;
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  auto log = std::make_shared<const SensorLog>(std::move(sim->log));
  auto library = BuildKeyframeLibrary(*InMemoryLogSource(log), gt, KeyframeBuilderConfig{});
  EXPECT_TRUE(library.ok()) << library.status().ToString();
  if (!library.ok()) return nullptr;
  auto map = std::make_shared<HybridMap>();
  map->grids[kLocalizationGrid] = sim->world_grid;
  map->keyframes = std::move(library->keyframes);
  return map;
}

}  // namespace locstudio::testing
