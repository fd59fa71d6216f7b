#include "engine/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <optional>
#include <string>

#include "engine/core/rng.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/imu_sim.h"
#include "engine/sim/lidar_sim.h"
#include "engine/sim/odometry_sim.h"

namespace locstudio {

namespace {

constexpr int kCancelCheckEvery = 64;

std::vector<Eigen::Vector2d> FreeSeeds(const Scenario& sc) {
  std::vector<Eigen::Vector2d> seeds;
  for (const auto& w : sc.waypoints) seeds.emplace_back(w.x_m, w.y_m);
  for (const auto& k : sc.kidnaps) seeds.push_back(k.pose.translation());
  return seeds;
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

std::vector<CameraPerson> PeopleAt(const std::vector<PersonTrack>& tracks, double t, double height_m) {
  std::vector<CameraPerson> people(tracks.size());
  for (std::size_t p = 0; p < tracks.size(); ++p) {
    people[p] = {tracks[p].PositionAt(t), tracks[p].radius_m, height_m, tracks[p].id};
  }
  return people;
}

// The camera's frames and their ground truth, on `gl` or a context of our own.
Status SimulateCamera(const Scenario& scenario, const World& world, const RobotMotion& motion, std::uint64_t seed,
                      const GlGetProcFn* gl, const ProgressFn& progress, const CancelToken* cancel,
                      const CameraFrameSink& sink, SimulationResult* result, std::vector<RgbdFrame>* frames) {
  std::unique_ptr<OffscreenContext> own;
  GlGetProcFn get_proc;
  if (gl != nullptr) {
    get_proc = *gl;
  } else {
    auto ctx = OffscreenContext::Create(1, 1);
    if (!ctx.ok()) {
      return Status(ctx.status().code(), "camera: the RGB-D camera needs OpenGL and none is available (" +
                                             ctx.status().message() + "); set camera.enabled=false");
    }
    own = std::move(*ctx);
    LS_RETURN_IF_ERROR(own->MakeCurrent());
    get_proc = OffscreenContext::GetProcFn();
  }
  Rng rng(seed);
  const std::uint64_t noise_seed = rng.Fork(), texture_seed = rng.Fork();
  auto camera =
      CameraSim::Create(scenario.camera, world, scenario.world.appearance, noise_seed, texture_seed, get_proc);
  if (!camera.ok()) return Status(camera.status().code(), "camera: " + camera.status().message());
  const std::vector<Timestamp> stamps = SampleStamps(scenario.camera.rate_hz, scenario.settings.duration_s);
  frames->reserve(stamps.size());
  result->camera_truth.reserve(stamps.size());
  std::future<RgbdFrame> pending;  // after `camera`: waited for before the camera goes
  const auto take = [&]() -> Status {
    RgbdFrame frame = pending.get();
    if (sink) LS_RETURN_IF_ERROR(sink(&frame));
    frames->push_back(std::move(frame));
    return Status::Ok();
  };
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (cancel != nullptr && cancel->cancelled()) return Cancelled();
    if (i % 8 == 0) {
      ReportProgress(progress, 0.2 + 0.7 * static_cast<double>(i) / static_cast<double>(stamps.size()), "camera");
    }
    const double t = StampToSeconds(stamps[i]);
    const Pose2 pose = motion.PoseAt(t);
    const std::vector<CameraPerson> people = PeopleAt(result->people, t, scenario.camera.person_height_m);
    LS_ASSIGN_OR_RETURN(CameraSim::Rendered rendered, (*camera)->Render(stamps[i], pose, people));
    // The previous frame's noise ran on a worker while this one rendered.
    if (pending.valid()) LS_RETURN_IF_ERROR(take());
    pending = std::async(std::launch::async, [sim = camera->get(), r = std::move(rendered)]() mutable {
      return sim->Finish(std::move(r));
    });
    result->camera_truth.push_back({stamps[i], (*camera)->CountVisible(pose, people, world.grid())});
  }
  if (pending.valid()) LS_RETURN_IF_ERROR(take());
  camera->reset();  // GL objects go while the context is current
  return Status::Ok();
}

// The mounts of the simulated sensors (unset: the sensor is disabled).
struct Mounts {
  std::optional<Pose2> T_base_laser;
  std::optional<Pose2> T_base_imu;
};

// The streams, each in time order.
struct Streams {
  std::vector<LaserScan> scans;
  std::vector<Odometry> odometry;
  std::vector<Imu> imu;
  std::vector<RgbdFrame> frames;
  std::vector<GroundTruthPose> truth;
  Mounts mounts;
};

// The LiDAR's scans along the motion, the people as circles where they are
// at each scan's time.
Status ScanLidar(const Scenario& scenario, const World& world, const RobotMotion& motion, LidarSim& lidar,
                 const std::vector<PersonTrack>& tracks, const ProgressFn& progress, const CancelToken* cancel,
                 std::vector<LaserScan>* scans) {
  const double lidar_share = scenario.camera.enabled ? 0.2 : 0.9;
  const std::vector<Timestamp> stamps = SampleStamps(scenario.lidar.rate_hz, scenario.settings.duration_s);
  std::vector<Circle> people(tracks.size());
  scans->reserve(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (i % kCancelCheckEvery == 0) {
      if (cancel != nullptr && cancel->cancelled()) return Cancelled();
      ReportProgress(progress, lidar_share * static_cast<double>(i) / static_cast<double>(stamps.size()), "lidar");
    }
    const double t = StampToSeconds(stamps[i]);
    for (std::size_t p = 0; p < people.size(); ++p) people[p] = {tracks[p].PositionAt(t), tracks[p].radius_m};
    scans->push_back(lidar.Scan(stamps[i], motion.PoseAt(t), world, people));
  }
  return Status::Ok();
}

// Wheel odometry: the driven motion between consecutive stamps, with drift.
std::vector<Odometry> DriveOdometry(const Scenario& scenario, const RobotMotion& motion, std::uint64_t seed) {
  OdometrySim sim(scenario.odometry, seed);
  const std::vector<Timestamp> stamps = SampleStamps(scenario.odometry.rate_hz, scenario.settings.duration_s);
  std::vector<Odometry> odometry;
  odometry.reserve(stamps.size());
  odometry.push_back(sim.Start(stamps.front()));
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    const double t0 = StampToSeconds(stamps[i - 1]), t1 = StampToSeconds(stamps[i]);
    odometry.push_back(sim.Step(stamps[i], motion.DrivenMotion(t0, t1), t1 - t0));
  }
  return odometry;
}

std::vector<Imu> SampleImu(const Scenario& scenario, const RobotMotion& motion, ImuSim& sim) {
  const std::vector<Timestamp> stamps = SampleStamps(scenario.imu.rate_hz, scenario.settings.duration_s);
  std::vector<Imu> imu;
  imu.reserve(stamps.size());
  for (const Timestamp stamp : stamps) {
    imu.push_back(sim.Sample(stamp, motion.StateAt(StampToSeconds(stamp)), 1.0 / scenario.imu.rate_hz));
  }
  return imu;
}

// One Rng per component, forked from the scenario's seed in a fixed order
// (append new ones last).
struct ComponentSeeds {
  std::uint64_t lidar = 0, odometry = 0, imu = 0, people = 0, camera = 0;
};

ComponentSeeds ForkSeeds(int seed) {
  Rng master(static_cast<std::uint64_t>(seed));
  ComponentSeeds seeds;
  seeds.lidar = master.Fork();
  seeds.odometry = master.Fork();
  seeds.imu = master.Fork();
  seeds.people = master.Fork();
  seeds.camera = master.Fork();
  return seeds;
}

// Step 2: every enabled sensor along the planned motion (the people of
// `result` in the LiDAR and the camera; the camera's truth into `result`),
// then the ground-truth poses.
Expected<Streams> RenderSensors(const Scenario& scenario, const World& world, const RobotMotion& motion,
                                const ComponentSeeds& seeds, const GlGetProcFn* gl, const ProgressFn& progress,
                                const CancelToken* cancel, const CameraFrameSink& frame_sink,
                                SimulationResult* result) {
  Streams streams;
  if (scenario.lidar.enabled) {
    LidarSim lidar(scenario.lidar, seeds.lidar);
    LS_RETURN_IF_ERROR(ScanLidar(scenario, world, motion, lidar, result->people, progress, cancel, &streams.scans));
    streams.mounts.T_base_laser = lidar.T_base_laser();
  }
  if (scenario.odometry.enabled) streams.odometry = DriveOdometry(scenario, motion, seeds.odometry);
  if (scenario.imu.enabled) {
    ImuSim imu(scenario.imu, seeds.imu);
    streams.imu = SampleImu(scenario, motion, imu);
    streams.mounts.T_base_imu = imu.T_base_imu();
  }
  if (scenario.camera.enabled) {
    LS_RETURN_IF_ERROR(SimulateCamera(scenario, world, motion, seeds.camera, gl, progress, cancel, frame_sink, result,
                                      &streams.frames));
  }
  for (const Timestamp stamp : SampleStamps(scenario.settings.ground_truth_rate_hz, scenario.settings.duration_s)) {
    streams.truth.push_back({stamp, Pose3::FromPose2(motion.PoseAt(StampToSeconds(stamp)))});
  }
  return streams;
}

// Step 3: the streams into one log, by stamp; ties in stream order laser,
// odometry, imu, rgbd, ground truth.
void MergeStreams(Streams& streams, SensorLog* log) {
  std::vector<LaserScan>& scans = streams.scans;
  const std::vector<Odometry>& odometry = streams.odometry;
  const std::vector<Imu>& imu = streams.imu;
  std::vector<RgbdFrame>& frames = streams.frames;
  const std::vector<GroundTruthPose>& truth = streams.truth;
  std::size_t a = 0, b = 0, c = 0, d = 0, e = 0;
  constexpr Timestamp kNone = std::numeric_limits<Timestamp>::max();
  while (a < scans.size() || b < odometry.size() || c < imu.size() || d < truth.size() || e < frames.size()) {
    const Timestamp ta = a < scans.size() ? scans[a].stamp : kNone;
    const Timestamp tb = b < odometry.size() ? odometry[b].stamp : kNone;
    const Timestamp tc = c < imu.size() ? imu[c].stamp : kNone;
    const Timestamp td = d < truth.size() ? truth[d].stamp : kNone;
    const Timestamp te = e < frames.size() ? frames[e].stamp : kNone;
    const Timestamp t = std::min({ta, tb, tc, td, te});
    if (ta == t) {
      log->Add(std::move(scans[a++]));
    } else if (tb == t) {
      log->Add(odometry[b++]);
    } else if (tc == t) {
      log->Add(imu[c++]);
    } else if (te == t) {
      log->Add(std::move(frames[e++]));
    } else {
      log->Add(truth[d++]);
    }
  }
}

// Step 4: the scenario and what the log cannot carry otherwise, as params
// and extrinsics.
void FillMetadata(const Scenario& scenario, const SimulationResult& r, const Mounts& mounts, SensorLog& log) {
  log.name = scenario.settings.name;
  log.source = "simulator";
  Scenario copy = scenario;  // Views() binds mutable instances; only read here
  for (const ConfigView& view : copy.Views()) {
    for (const BoundField& f : view.fields()) log.params["sim." + view.section() + "." + f.info->key] = view.GetText(f);
  }
  log.params["sim.walls"] = std::to_string(scenario.walls.size());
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
  return World::FromWalls(scenario.walls, scenario.regions, scenario.world.appearance, scenario.world.resolution_m,
                          scenario.world.margin_m, FreeSeeds(scenario));
}

Expected<SimulationResult> Simulate(const Scenario& scenario, const OccupancyGrid* map, const ProgressFn& progress,
                                    const CancelToken* cancel, const GlGetProcFn* gl,
                                    const CameraFrameSink& frame_sink) {
  LS_RETURN_IF_ERROR(scenario.Validate());
  LS_ASSIGN_OR_RETURN(const World world, BuildWorld(scenario, map));
  LS_RETURN_IF_ERROR(CheckPathClear(scenario, world));
  const ComponentSeeds seeds = ForkSeeds(scenario.settings.seed);
  SimulationResult result;

  // 1. Plan the motion: the robot's path with its kidnaps, the people's tracks.
  ReportProgress(progress, 0.0, "planning");
  const RobotMotion motion = RobotMotion::Plan(scenario);
  result.kidnaps = motion.kidnaps();
  LS_ASSIGN_OR_RETURN(result.people, SimulatePeople(scenario.people, world, scenario.settings.duration_s,
                                                    scenario.settings.people_step_s, seeds.people));

  // 2. Render the sensors along it.
  LS_ASSIGN_OR_RETURN(Streams streams,
                      RenderSensors(scenario, world, motion, seeds, gl, progress, cancel, frame_sink, &result));

  // 3. Stage everything in one log, with the world a localizer gets.
  ReportProgress(progress, 0.95, "merging");
  MergeStreams(streams, &result.log);
  result.world_grid = world.grid();
  result.walls = world.walls();
  FillMetadata(scenario, result, streams.mounts, result.log);
  ReportProgress(progress, 1.0, "done");
  return result;
}

}  // namespace locstudio
