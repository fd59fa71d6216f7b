#include "engine/sim/scenario.h"

#include <cmath>
#include <string>

namespace locstudio {

namespace {

// Caps that keep a typo in a scenario file from allocating gigabytes.
constexpr double kMaxEvents = 5e7;         // all sensor events together
constexpr double kMaxRanges = 2e8;         // floats in all scans together
constexpr double kMaxPeopleSamples = 5e7;  // people x steps
constexpr int kMaxPeople = 1000;
constexpr double kMaxImageBytes = 1.2e10;
constexpr double kMaxCoordinate = 1e5;  // metres

const std::vector<std::string>& AppearanceChoices() {
  static const std::vector<std::string> choices{"textured", "plain"};
  return choices;
}

bool IsAppearance(const std::string& s) {
  for (const auto& c : AppearanceChoices()) {
    if (c == s) return true;
  }
  return false;
}

bool Finite(const Eigen::Vector2d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::abs(p.x()) <= kMaxCoordinate &&
         std::abs(p.y()) <= kMaxCoordinate;
}

std::string Item(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

Status ValidatePeople(const std::vector<PeopleGroup>& people) {
  for (std::size_t i = 0; i < people.size(); ++i) {
    const PeopleGroup& g = people[i];
    const std::string name = Item("people", i);
    if (g.count < 0 || g.count > kMaxPeople)
      return InvalidArgument(name + ".count: expected 0.." + std::to_string(kMaxPeople));
    if (g.motion != "path" && g.motion != "random_walk") {
      return InvalidArgument(name + ".motion: expected path or random_walk, got '" + g.motion + "'");
    }
    if (g.motion == "path" && g.path.empty())
      return InvalidArgument(name + ".path: motion path needs at least one point");
    if (g.motion == "random_walk" && !g.has_spawn_box && g.spread_m <= 0.0 && g.count > 1) {
      // All would start on one spot; allowed but almost certainly a mistake.
      return InvalidArgument(name + ": several random walkers need a spawn_box or a spread > 0");
    }
    for (const auto& p : g.path) {
      if (!Finite(p)) return InvalidArgument(name + ".path: coordinates must be finite and within 1e5 m");
    }
    if (!Finite(g.start) || !Finite(g.spawn_min) || !Finite(g.spawn_max)) {
      return InvalidArgument(name + ": coordinates must be finite and within 1e5 m");
    }
    if (g.has_spawn_box && (g.spawn_max.x() <= g.spawn_min.x() || g.spawn_max.y() <= g.spawn_min.y())) {
      return InvalidArgument(name + ".spawn_box: expected [xmin, ymin, xmax, ymax] with min < max");
    }
    auto in = [&](double v, double lo, double hi, const char* key) -> Status {
      if (!(v >= lo && v <= hi)) {
        return InvalidArgument(name + "." + key + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                               ", " + std::to_string(hi) + "]");
      }
      return Status::Ok();
    };
    LS_RETURN_IF_ERROR(in(g.speed_mps, 0.0, 5.0, "speed"));
    LS_RETURN_IF_ERROR(in(g.speed_sigma_mps, 0.0, 2.0, "speed_sigma"));
    LS_RETURN_IF_ERROR(in(g.radius_m, 0.01, 2.0, "radius"));
    LS_RETURN_IF_ERROR(in(g.spread_m, 0.0, 1000.0, "spread"));
    LS_RETURN_IF_ERROR(in(g.lateral_spread_m, 0.0, 100.0, "lateral_spread"));
    LS_RETURN_IF_ERROR(in(g.turn_sigma_rad, 0.0, 10.0, "turn_sigma"));
  }
  return Status::Ok();
}

}  // namespace

const FieldTable<ScenarioSettings>& ScenarioSettings::Fields() {
  using C = ScenarioSettings;
  static const auto table =
      FieldTable<C>()
          .String("name", &C::name, "scenario name (the SensorLog's name)")
          .Int("seed", &C::seed, "", 0, 2147483647, "random seed; same seed, same data bit for bit")
          .Double("duration", &C::duration_s, "s", 0.1, 86400.0, "simulated time")
          .Double("ground_truth_rate", &C::ground_truth_rate_hz, "Hz", 0.1, 1000.0, "rate of ground-truth poses")
          .Double("people_step", &C::people_step_s, "s", 0.001, 1.0, "time step of the people simulation");
  return table;
}
Status ScenarioSettings::Validate() const { return Status::Ok(); }

const FieldTable<WorldSettings>& WorldSettings::Fields() {
  using C = WorldSettings;
  static const auto table =
      FieldTable<C>()
          .String("map", &C::map, "map_server map (YAML) of the world; empty: use the walls")
          .Double("resolution", &C::resolution_m, "m", 0.005, 1.0, "cell size of the grid rasterized from the walls")
          .Double("margin", &C::margin_m, "m", 0.0, 100.0, "border around the walls in that grid")
          .Choice("appearance", &C::appearance, AppearanceChoices(),
                  "wall appearance outside every region (for the RGB-D camera)")
          .Int("texture_seed", &C::texture_seed, "", -1, 2147483647,
               "posters of the textured walls: those of a run with this scenario seed; -1 = this run's seed");
  return table;
}
Status WorldSettings::Validate() const { return Status::Ok(); }

const FieldTable<RobotSettings>& RobotSettings::Fields() {
  using C = RobotSettings;
  static const auto table =
      FieldTable<C>()
          .Double("speed", &C::speed_mps, "m/s", 0.01, 10.0, "cruise speed of segments without their own")
          .Double("max_accel", &C::max_accel_mps2, "m/s^2", 0.01, 20.0, "tangential acceleration and braking")
          .Double("max_lateral_accel", &C::max_lateral_accel_mps2, "m/s^2", 0.01, 20.0,
                  "centripetal acceleration cap on smooth turns")
          .Choice("turn", &C::turn, {"smooth", "in_place"},
                  "smooth: arcs through waypoints; in_place: stop and rotate at each waypoint")
          .Double("turn_radius", &C::turn_radius_m, "m", 0.01, 100.0, "arc radius of smooth turns")
          .Double("turn_rate", &C::turn_rate_rps, "rad/s", 0.01, 10.0, "peak yaw rate of in-place rotations")
          .Double("turn_accel", &C::turn_accel_rps2, "rad/s^2", 0.01, 50.0, "yaw acceleration of in-place rotations")
          .Double("max_smooth_turn", &C::max_smooth_turn_rad, "rad", 0.0, 3.1, "sharper corners turn in place")
          .Bool("use_start_yaw", &C::use_start_yaw, "start at start_yaw instead of facing the second waypoint")
          .Double("start_yaw", &C::start_yaw_rad, "rad", -7.0, 7.0, "initial heading (with use_start_yaw)");
  return table;
}
Status RobotSettings::Validate() const { return Status::Ok(); }

const FieldTable<LidarSettings>& LidarSettings::Fields() {
  using C = LidarSettings;
  static const auto table =
      FieldTable<C>()
          .Bool("enabled", &C::enabled, "simulate the 2-D LiDAR")
          .String("sensor", &C::sensor, "sensor name of the scans")
          .Double("rate", &C::rate_hz, "Hz", 0.1, 200.0, "scan rate")
          .Double("fov", &C::fov_rad, "rad", 0.01, 6.283185307179586, "field of view, centred on the laser x-axis")
          .Int("beams", &C::beams, "", 2, 20000, "beams per scan")
          .Double("range_min", &C::range_min_m, "m", 0.0, 10.0, "closer returns are reported as range_max")
          .Double("range_max", &C::range_max_m, "m", 0.1, 1000.0, "no return reads range_max")
          .Double("range_sigma", &C::range_sigma_m, "m", 0.0, 10.0, "Gaussian range noise")
          .Double("dropout", &C::dropout_probability, "", 0.0, 1.0, "probability that a beam gives no return")
          .Double("x", &C::x_m, "m", -100.0, 100.0, "laser x in the base frame")
          .Double("y", &C::y_m, "m", -100.0, 100.0, "laser y in the base frame")
          .Double("yaw", &C::yaw_rad, "rad", -7.0, 7.0, "laser yaw in the base frame");
  return table;
}
Status LidarSettings::Validate() const {
  if (range_min_m >= range_max_m) return InvalidArgument("range_min: must be below range_max");
  if (sensor.empty()) return InvalidArgument("sensor: must not be empty");
  return Status::Ok();
}

const FieldTable<OdometrySettings>& OdometrySettings::Fields() {
  using C = OdometrySettings;
  static const auto table =
      FieldTable<C>()
          .Bool("enabled", &C::enabled, "simulate wheel odometry")
          .Double("rate", &C::rate_hz, "Hz", 0.1, 1000.0, "odometry rate")
          .Double("alpha1", &C::alpha1, "", 0.0, 10.0, "rotation variance per squared rotation")
          .Double("alpha2", &C::alpha2, "rad^2/m^2", 0.0, 10.0, "rotation variance per squared translation")
          .Double("alpha3", &C::alpha3, "", 0.0, 10.0, "translation variance per squared translation")
          .Double("alpha4", &C::alpha4, "m^2/rad^2", 0.0, 10.0, "translation variance per squared rotation");
  return table;
}
Status OdometrySettings::Validate() const { return Status::Ok(); }

const FieldTable<ImuSettings>& ImuSettings::Fields() {
  using C = ImuSettings;
  static const auto table =
      FieldTable<C>()
          .Bool("enabled", &C::enabled, "simulate the IMU")
          .Double("rate", &C::rate_hz, "Hz", 0.1, 2000.0, "IMU rate")
          .Double("gyro_noise_density", &C::gyro_noise_density, "rad/s/sqrt(Hz)", 0.0, 1.0, "gyro white noise")
          .Double("accel_noise_density", &C::accel_noise_density, "m/s^2/sqrt(Hz)", 0.0, 10.0,
                  "accelerometer white noise")
          .Double("gyro_bias_random_walk", &C::gyro_bias_random_walk, "rad/s^2/sqrt(Hz)", 0.0, 1.0,
                  "gyro bias random walk")
          .Double("accel_bias_random_walk", &C::accel_bias_random_walk, "m/s^3/sqrt(Hz)", 0.0, 10.0,
                  "accelerometer bias random walk")
          .Double("gravity", &C::gravity_mps2, "m/s^2", 0.0, 20.0, "gravity (the accelerometer reads +g on z at rest)")
          .Double("x", &C::x_m, "m", -100.0, 100.0, "IMU x in the base frame")
          .Double("y", &C::y_m, "m", -100.0, 100.0, "IMU y in the base frame")
          .Double("yaw", &C::yaw_rad, "rad", -7.0, 7.0, "IMU yaw in the base frame");
  return table;
}
Status ImuSettings::Validate() const { return Status::Ok(); }

const FieldTable<CameraSettings>& CameraSettings::Fields() {
  using C = CameraSettings;
  static const auto table =
      FieldTable<C>()
          .Bool("enabled", &C::enabled, "simulate the RGB-D camera (needs OpenGL: OSMesa or the GUI's context)")
          .String("sensor", &C::sensor, "sensor name of the camera (extrinsics)")
          .Double("rate", &C::rate_hz, "Hz", 0.1, 120.0, "frame rate")
          .Int("width", &C::width, "px", 16, 4096, "image width")
          .Int("height", &C::height, "px", 16, 4096, "image height")
          .Double("fx", &C::fx, "px", 1.0, 100000.0, "focal length x")
          .Double("fy", &C::fy, "px", 1.0, 100000.0, "focal length y")
          .Double("cx", &C::cx, "px", -1.0, 4096.0, "principal point x; -1: the image centre")
          .Double("cy", &C::cy, "px", -1.0, 4096.0, "principal point y; -1: the image centre")
          .Double("near", &C::near_m, "m", 0.01, 10.0, "near clip plane")
          .Double("far", &C::far_m, "m", 0.1, 10000.0, "far clip plane of the colour image")
          .Double("max_depth", &C::max_depth_m, "m", 0.1, 13.0, "farther surfaces give no depth (0)")
          .Double("depth_sigma_a", &C::depth_sigma_a_m, "m", 0.0, 1.0, "depth noise sigma = a + b z^2: constant part")
          .Double("depth_sigma_b", &C::depth_sigma_b_per_m, "1/m", 0.0, 1.0, "depth noise: quadratic part")
          .Double("color_sigma", &C::color_sigma, "", 0.0, 100.0, "colour noise per channel (8-bit levels)")
          .Double("psf_sigma", &C::psf_sigma_px, "px", 0.0, 5.0,
                  "lens blur (Gaussian sigma) that softens the renderer's staircase edges; 0 = off")
          .Double("exposure", &C::exposure_s, "s", 0.0, 0.2,
                  "exposure time for the motion blur along each pixel's image motion; 0 = no blur")
          .Double("max_incidence_deg", &C::max_incidence_deg, "deg", 0.0, 90.0,
                  "no depth where the view meets the surface more than this from its normal; 0 = off")
          .Double("dark_level", &C::dark_level, "", 0.0, 255.0,
                  "no depth where the intensity (0..255) is below this (weak return); 0 = off")
          .Double("x", &C::x_m, "m", -100.0, 100.0, "camera x in the base frame")
          .Double("y", &C::y_m, "m", -100.0, 100.0, "camera y in the base frame")
          .Double("z", &C::height_m, "m", 0.01, 10.0, "camera height above the floor")
          .Double("yaw", &C::yaw_rad, "rad", -7.0, 7.0, "camera yaw in the base frame")
          .Double("pitch", &C::pitch_rad, "rad", -1.5, 1.5, "camera pitch, positive looks down")
          .Double("wall_height", &C::wall_height_m, "m", 0.1, 100.0, "height of the extruded walls (and the ceiling)")
          .Double("person_height", &C::person_height_m, "m", 0.1, 3.0, "height of the people")
          .Double("people_range", &C::people_range_m, "m", 0.1, 100.0,
                  "people farther than this do not count as visible in the ground truth");
  return table;
}
Status CameraSettings::Validate() const {
  if (far_m <= near_m) return InvalidArgument("far: must be above near");
  if (sensor.empty()) return InvalidArgument("sensor: must not be empty");
  if (cx > width || cy > height) return InvalidArgument("cx, cy: the principal point must lie in the image");
  return Status::Ok();
}

std::vector<ConfigView> Scenario::Views() {
  return {Bind("scenario", settings), Bind("world", world), Bind("robot", robot),  Bind("lidar", lidar),
          Bind("odometry", odometry), Bind("imu", imu),     Bind("camera", camera)};
}

int Scenario::PeopleCount() const {
  long total = 0;
  for (const auto& g : people) total += g.count;
  return static_cast<int>(std::min<long>(total, 2147483647L));
}

Status Scenario::Validate() const {
  LS_RETURN_IF_ERROR(ValidateFields());
  return ValidateSize();
}

Status Scenario::ValidateFields() const {
  LS_RETURN_IF_ERROR(ValidateConfig(settings, "scenario"));
  LS_RETURN_IF_ERROR(ValidateConfig(world, "world"));
  LS_RETURN_IF_ERROR(ValidateConfig(robot, "robot"));
  LS_RETURN_IF_ERROR(ValidateConfig(lidar, "lidar"));
  LS_RETURN_IF_ERROR(ValidateConfig(odometry, "odometry"));
  LS_RETURN_IF_ERROR(ValidateConfig(imu, "imu"));
  LS_RETURN_IF_ERROR(ValidateConfig(camera, "camera"));

  if (world.map.empty() && walls.empty()) return InvalidArgument("world: give either a map or a list of walls");
  if (!world.map.empty() && !walls.empty()) return InvalidArgument("world: give a map or walls, not both");
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (!Finite(walls[i].a) || !Finite(walls[i].b)) {
      return InvalidArgument(Item("world.walls", i) + ": coordinates must be finite and within 1e5 m");
    }
    if (!walls[i].appearance.empty() && !IsAppearance(walls[i].appearance)) {
      return InvalidArgument(Item("world.walls", i) + ".appearance: expected textured or plain, got '" +
                             walls[i].appearance + "'");
    }
  }
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const auto& r = regions[i];
    if (!Finite(r.min) || !Finite(r.max) || r.max.x() <= r.min.x() || r.max.y() <= r.min.y()) {
      return InvalidArgument(Item("world.regions", i) + ".box: expected [xmin, ymin, xmax, ymax] with min < max");
    }
    if (!IsAppearance(r.appearance)) {
      return InvalidArgument(Item("world.regions", i) + ".appearance: expected textured or plain, got '" +
                             r.appearance + "'");
    }
  }

  if (waypoints.empty()) return InvalidArgument("robot.waypoints: need at least the start position");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    if (!Finite({w.x_m, w.y_m})) return InvalidArgument(Item("robot.waypoints", i) + ": coordinates must be finite");
    if (!(w.speed_mps >= 0.0 && w.speed_mps <= 10.0)) {
      return InvalidArgument(Item("robot.waypoints", i) + ".speed: expected 0 (robot.speed) .. 10 m/s");
    }
    if (!(w.pause_s >= 0.0 && w.pause_s <= settings.duration_s)) {
      return InvalidArgument(Item("robot.waypoints", i) + ".pause: expected 0 .. duration s");
    }
  }

  LS_RETURN_IF_ERROR(ValidatePeople(people));
  if (PeopleCount() > kMaxPeople) return InvalidArgument("people: more than 1000 people in all");

  for (std::size_t i = 0; i < camera_covers.size(); ++i) {
    const CameraCoverSpec& c = camera_covers[i];
    if (!(c.t_s >= 0.0 && c.t_s < settings.duration_s) || !(c.duration_s > 0.0)) {
      return InvalidArgument(Item("camera_covers", i) + ": t must lie in [0, duration) and duration be > 0 s");
    }
  }
  double last_t = 0.0;
  for (std::size_t i = 0; i < kidnaps.size(); ++i) {
    const KidnapSpec& k = kidnaps[i];
    const std::string name = Item("kidnaps", i);
    if (!(k.t_s > last_t && k.t_s < settings.duration_s)) {
      return InvalidArgument(name + ".t: kidnap times must increase and lie inside (0, duration)");
    }
    last_t = k.t_s;
    if (!Finite(k.pose.translation()) || !std::isfinite(k.pose.yaw())) {
      return InvalidArgument(name + ".pose: coordinates must be finite");
    }
    if (k.resume < -1 || k.resume >= static_cast<int>(waypoints.size())) {
      return InvalidArgument(name + ".resume: expected -1 or a waypoint index below " +
                             std::to_string(waypoints.size()));
    }
  }
  return Status::Ok();
}

Status Scenario::ValidateSize() const {
  // Size guards (a rate or duration typo must not allocate gigabytes).
  const double d = settings.duration_s;
  const double scans = lidar.enabled ? d * lidar.rate_hz : 0.0;
  const double events = scans + d * settings.ground_truth_rate_hz + (odometry.enabled ? d * odometry.rate_hz : 0.0) +
                        (imu.enabled ? d * imu.rate_hz : 0.0) + (camera.enabled ? d * camera.rate_hz : 0.0);
  if (events > kMaxEvents) return InvalidArgument("scenario: more than 5e7 sensor events; shorten duration or rates");
  if (scans * lidar.beams > kMaxRanges) {
    return InvalidArgument("lidar: more than 2e8 range readings in all; lower beams, rate or duration");
  }
  // The frames take this much in memory (Simulate) or on disk, before PNG
  // compression (colour 3 + depth 2 bytes a pixel).
  if (camera.enabled && d * camera.rate_hz * camera.width * camera.height * 5.0 > kMaxImageBytes) {
    return InvalidArgument("camera: the frames would take more than 12 GB; lower rate, size or duration");
  }
  if (PeopleCount() * (d / settings.people_step_s) > kMaxPeopleSamples) {
    return InvalidArgument("scenario.people_step: too many people samples; raise people_step or shorten duration");
  }
  return Status::Ok();
}

}  // namespace locstudio
