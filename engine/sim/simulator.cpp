#include "engine/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/sim/camera_sim.h"
#include "engine/sim/sensor_streams.h"

namespace locstudio {

namespace {

using sim_internal::Mounts;

constexpr int kCancelCheckEvery = 64;

std::vector<Eigen::Vector2d> FreeSeeds(const Scenario& sc) {
  std::vector<Eigen::Vector2d> seeds;
  for (const auto& w : sc.waypoints) seeds.emplace_back(w.x_m, w.y_m);
  for (const auto& k : sc.kidnaps) seeds.push_back(k.pose.translation());
  return seeds;
}

// The walls of `scenario` but those with change `without`.
std::vector<WallSegment> WallsOf(const Scenario& scenario, WallChange without) {
  std::vector<WallSegment> walls;
  for (const WallSegment& w : scenario.walls) {
    if (w.change != without) walls.push_back(w);
  }
  return walls;
}

std::string PointText(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%g, %g)", p.x(), p.y());
  return buf;
}

// The robot drives waypoint to waypoint: no leg may pass through a wall (a
// waypoint outside the world would take it through one).
Status CheckPathClear(const Scenario& scenario, const World& world) {
  const auto& wp = scenario.waypoints;
  for (std::size_t i = 0; i + 1 < wp.size(); ++i) {
    const Eigen::Vector2d a(wp[i].x_m, wp[i].y_m), b(wp[i + 1].x_m, wp[i + 1].y_m);
    const World::Crossing c = world.FirstCrossing(a, b);
    if (!c.crosses) continue;
    std::string wall;
    if (c.wall >= 0) {
      const WallSegment& w = world.walls()[static_cast<std::size_t>(c.wall)];
      wall = "the wall " + PointText(w.a) + "-" + PointText(w.b);
    } else {
      wall = "an occupied cell of world.map";
    }
    return InvalidArgument("robot.waypoints[" + std::to_string(i + 1) + "] " + PointText(b) +
                           ": the path from robot.waypoints[" + std::to_string(i) + "] " + PointText(a) + " crosses " +
                           wall + " at " + PointText(c.at) + "; move the waypoint or add one around the wall");
  }
  return Status::Ok();
}

// Step 3: the scenario and what the log cannot carry otherwise, as params
// and extrinsics.
void FillMetadata(const Scenario& scenario, const SimulationResult& r, const Mounts& mounts, SensorLog& log) {
  log.name = scenario.settings.name;
  log.source = "simulator";
  Scenario copy = scenario;  // Views() binds mutable instances; only read here
  for (const ConfigView& view : copy.Views()) {
    for (const BoundField& f : view.fields()) log.params["sim." + view.section() + "." + f.info->key] = view.GetText(f);
  }
  log.params["sim.walls"] = std::to_string(scenario.walls.size());
  const auto changes = [&](WallChange c) {
    return std::to_string(std::count_if(scenario.walls.begin(), scenario.walls.end(),
                                        [c](const WallSegment& w) { return w.change == c; }));
  };
  log.params["sim.walls_added"] = changes(WallChange::kAdded);
  log.params["sim.walls_removed"] = changes(WallChange::kRemoved);
  log.params["sim.people"] = std::to_string(r.people.size());
  std::string kidnaps;
  for (const auto& k : r.kidnaps) kidnaps += (kidnaps.empty() ? "" : ",") + std::to_string(k.stamp);
  log.params["sim.kidnap_stamps_ns"] = kidnaps;
  if (mounts.T_base_laser) log.extrinsics.push_back({scenario.lidar.sensor, Pose3::FromPose2(*mounts.T_base_laser)});
  if (mounts.T_base_imu) log.extrinsics.push_back({"imu", Pose3::FromPose2(*mounts.T_base_imu)});
  if (scenario.camera.enabled) {
    log.has_camera = true;
    log.camera = MakeCameraInfo(scenario.camera);
    log.extrinsics.push_back({scenario.camera.sensor, CameraMount(scenario.camera)});
    std::string visible;
    for (const auto& c : r.camera_truth) visible += (visible.empty() ? "" : ",") + std::to_string(c.visible_people);
    log.params["sim.camera.visible_people"] = visible;
  }
}

}  // namespace

std::vector<Timestamp> SampleStamps(double rate_hz, double duration_s) {
  std::vector<Timestamp> stamps;
  const Timestamp end = SecondsToStamp(duration_s);
  const double period_ns = 1e9 / rate_hz;
  stamps.reserve(static_cast<std::size_t>(duration_s * rate_hz) + 2);
  for (long k = 0;; ++k) {
    const auto stamp = static_cast<Timestamp>(std::llround(static_cast<double>(k) * period_ns));
    if (stamp > end) break;
    stamps.push_back(stamp);
  }
  return stamps;
}

Expected<World> BuildWorld(const Scenario& scenario, const OccupancyGrid* map) {
  if (!scenario.world.map.empty()) {
    if (map == nullptr || map->empty()) {
      return InvalidArgument("world.map: the scenario names the map '" + scenario.world.map +
                             "'; load it and pass the grid to the simulator");
    }
    return World::FromGrid(*map);
  }
  return World::FromWalls(WallsOf(scenario, WallChange::kRemoved), scenario.regions, scenario.world.appearance,
                          scenario.world.resolution_m, scenario.world.margin_m, FreeSeeds(scenario));
}

Expected<OccupancyGrid> BuildMapGrid(const Scenario& scenario, const World& world) {
  const bool changed = std::any_of(scenario.walls.begin(), scenario.walls.end(),
                                   [](const WallSegment& w) { return w.change != WallChange::kNone; });
  if (!changed || !world.has_walls()) return world.grid();
  LS_ASSIGN_OR_RETURN(const World mapped, World::FromWalls(WallsOf(scenario, WallChange::kAdded), scenario.regions,
                                                           scenario.world.appearance, scenario.world.resolution_m,
                                                           scenario.world.margin_m, FreeSeeds(scenario)));
  return mapped.grid();
}

std::uint64_t WorldTextureSeed(const Scenario& scenario) {
  const int seed = scenario.world.texture_seed >= 0 ? scenario.world.texture_seed : scenario.settings.seed;
  return sim_internal::ForkCameraSeeds(sim_internal::ForkSeeds(seed).camera).texture;
}

Expected<SimulationResult> SimulateToSink(const Scenario& scenario, const SensorEventSink& sink,
                                          const OccupancyGrid* map, const ProgressFn& progress,
                                          const CancelToken* cancel, const GlGetProcFn* gl) {
  LS_RETURN_IF_ERROR(scenario.Validate());
  LS_ASSIGN_OR_RETURN(const World world, BuildWorld(scenario, map));
  LS_RETURN_IF_ERROR(CheckPathClear(scenario, world));
  const sim_internal::ComponentSeeds seeds = sim_internal::ForkSeeds(scenario.settings.seed);
  SimulationResult result;

  // 1. Plan the motion: the robot's path with its kidnaps, the people's tracks.
  ReportProgress(progress, 0.0, "planning");
  const RobotMotion motion = RobotMotion::Plan(scenario);
  result.kidnaps = motion.kidnaps();
  LS_ASSIGN_OR_RETURN(result.people, SimulatePeople(scenario.people, world, scenario.settings.duration_s,
                                                    scenario.settings.people_step_s, seeds.people));

  // 2. Run the sensors along it, handing each event on in log order.
  LS_ASSIGN_OR_RETURN(auto streams,
                      sim_internal::SensorStreams::Create(scenario, world, motion, result.people, seeds, gl));
  for (std::size_t i = 0; !streams->done(); ++i) {
    if (i % kCancelCheckEvery == 0) {
      if (cancel != nullptr && cancel->cancelled()) return Cancelled();
      ReportProgress(progress, 0.99 * streams->Fraction(), "sensors");
    }
    LS_ASSIGN_OR_RETURN(SensorEvent event, streams->Next());
    LS_RETURN_IF_ERROR(sink(std::move(event)));
  }
  result.camera_truth = streams->camera_truth();
  const Mounts mounts = streams->mounts();
  streams.reset();  // the camera's GL objects go while its context is current

  // 3. The world a localizer gets, and the log's metadata.
  LS_ASSIGN_OR_RETURN(result.world_grid, BuildMapGrid(scenario, world));
  result.walls = world.walls();
  FillMetadata(scenario, result, mounts, result.log);
  ReportProgress(progress, 1.0, "done");
  return result;
}

Expected<SimulationResult> Simulate(const Scenario& scenario, const OccupancyGrid* map, const ProgressFn& progress,
                                    const CancelToken* cancel, const GlGetProcFn* gl,
                                    const CameraFrameSink& frame_sink) {
  SensorLog events;
  const SensorEventSink keep = [&](SensorEvent&& event) -> Status {
    if (auto* frame = std::get_if<RgbdFrame>(&event); frame != nullptr && frame_sink) {
      LS_RETURN_IF_ERROR(frame_sink(frame));
    }
    events.Add(std::move(event));
    return Status::Ok();
  };
  LS_ASSIGN_OR_RETURN(SimulationResult result, SimulateToSink(scenario, keep, map, progress, cancel, gl));
  // The metadata with the events.
  events.name = std::move(result.log.name);
  events.source = std::move(result.log.source);
  events.params = std::move(result.log.params);
  events.extrinsics = std::move(result.log.extrinsics);
  events.has_camera = result.log.has_camera;
  events.camera = std::move(result.log.camera);
  result.log = std::move(events);
  return result;
}

}  // namespace locstudio
