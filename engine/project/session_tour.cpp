// Session: map.keyframes: tour — the keyframe library of a mapping tour.
//
// The tour is the project's scenario (input.set and input.seed applied, as
// the run's input is made) simulated once more as a mapping run would be
// recorded: its kidnaps, people and camera covers removed (a keyframe
// library is built from a clean pass over the static world, seeing all
// the way: with the run's covers, the stretch the tour drove while the
// run's lens is covered had black keyframes only), the camera on at
// map.tour_camera_rate, its own seed (map.tour_seed; -1: the run's seed +
// 1000, so the tour's sensor noise is not the run's), its duration long
// enough to drive every waypoint, and
// world.texture_seed pinned to the run's so the camera sees the same
// posters (WorldTextureSeed). BuildKeyframeLibrary (the `keyframes`
// section) runs over the tour's ground truth, which is in the world frame,
// the frame of the project's map (build: world, or a map of the world).

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "engine/core/check.h"
#include "engine/io/map_server.h"
#include "engine/project/session.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/simulator.h"
#include "engine/vision/keyframe_builder.h"

namespace locstudio {

namespace {

// The run's scenario turned into its mapping tour (the file comment).
Scenario TourScenario(const Scenario& run, const ProjectMap& m) {
  Scenario tour = run;
  tour.kidnaps.clear();
  tour.people.clear();
  tour.camera_covers.clear();
  tour.camera.enabled = true;
  tour.camera.rate_hz = m.tour_camera_rate_hz;
  const long long derived = (static_cast<long long>(run.settings.seed) + 1000) % 2147483648LL;
  tour.settings.seed = m.tour_seed >= 0 ? m.tour_seed : static_cast<int>(derived);
  tour.world.texture_seed = run.world.texture_seed >= 0 ? run.world.texture_seed : run.settings.seed;
  // Every waypoint, however long it takes without the kidnaps' shortcuts:
  // the library covers the whole route.
  tour.settings.duration_s = std::max(run.settings.duration_s, RobotMotion::Plan(tour).PathEndTime() + 1.0);
  LS_CHECK(WorldTextureSeed(tour) == WorldTextureSeed(run)) << "the mapping tour sees another world";
  return tour;
}

}  // namespace

Status Session::BuildTourKeyframes(const ProgressFn& progress, const CancelToken& cancel) {
  LS_CHECK(map_ != nullptr) << "map.keyframes: tour without a map (Project::Validate refuses it)";
  const auto t0 = std::chrono::steady_clock::now();
  LS_ASSIGN_OR_RETURN(const Scenario run, LoadProjectScenario(project_));
  const Scenario tour = TourScenario(run, project_.map);
  if (Status s = tour.Validate(); !s.ok()) return Status(s.code(), "map.keyframes: tour: " + s.message());
  OccupancyGrid world_map;
  if (!tour.world.map.empty()) {
    LS_ASSIGN_OR_RETURN(world_map, ReadMapServerMap(tour.world.map));
  }
  ReportProgress(progress, 0.95, "mapping tour");
  auto sim =
      Simulate(tour, tour.world.map.empty() ? nullptr : &world_map, ProgressSlice(progress, 0.95, 0.98), &cancel);
  if (!sim.ok()) return Status(sim.status().code(), "map.keyframes: tour: " + sim.status().message());
  Trajectory gt;
  sim->log.ForEach<GroundTruthPose>([&](const GroundTruthPose& g) { gt.Add(g.stamp, g.T_world_base); });
  // The tour's log (its camera frames) goes when the library is built.
  std::shared_ptr<const LogSource> log = InMemoryLogSource(std::make_shared<const SensorLog>(std::move(sim->log)));
  sim->people.clear();
  auto library = BuildKeyframeLibrary(*log, gt, project_.keyframes, ProgressSlice(progress, 0.98, 0.99), &cancel);
  log.reset();
  if (!library.ok()) {
    return Status(library.status().code(), "map.keyframes: tour: " + library.status().message());
  }
  HybridMap hybrid = hybrid_map_ ? *hybrid_map_ : HybridMap();
  hybrid.grids[kLocalizationGrid] = *map_;
  hybrid.keyframes = std::move(library->keyframes);
  LS_RETURN_IF_ERROR(hybrid.Validate());
  info_.keyframe_source = "mapping tour (seed " + std::to_string(tour.settings.seed) + ", " +
                          std::to_string(hybrid.keyframes.size()) + " keyframes)";
  hybrid_map_ = std::make_shared<const HybridMap>(std::move(hybrid));
  info_.tour_s = SecondsSince(t0);
  return Status::Ok();
}

}  // namespace locstudio
