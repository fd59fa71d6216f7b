#pragma once
// Scenario: everything the 2-D simulator needs to produce a SensorLog — the
// world (an occupancy grid or a list of wall segments), the robot's path,
// people, kidnap events, the sensors and the seed.
//
// On disk a scenario is a YAML file (projects/<preset>/scenario.yaml). The
// flat sections (scenario, world, robot, lidar, odometry, imu) go through the
// config field tables, so the GUI's parameter panel and `section.key=value`
// overrides see them; the nested lists (world.walls, world.regions,
// robot.waypoints, people, kidnaps) have their own strict reader. Unknown keys
// are errors that name the key, the file and the line.
//
//   scenario: {name: demo, seed: 7, duration: 60}
//   world:
//     walls:
//       - [0, 0, 10, 0]                              # one segment x0 y0 x1 y1
//       - {points: [[0, 2], [10, 2]], appearance: plain}  # a polyline
//       - {box: [4, 0.5, 5, 1.5]}                    # a closed rectangle
//       - {box: [7, 0.2, 7.6, 0.8], change: added}   # in the world, not in the map
//       - {points: [[3, 2], [4, 2]], change: removed} # in the map, gone from the world
//     regions: [{box: [0, 0, 5, 2], appearance: textured}]
//   robot:
//     speed: 0.8
//     waypoints: [[1, 1], {x: 9, y: 1, speed: 1.5, pause: 2}]
//   people:
//     - {count: 3, motion: random_walk, spawn_box: [2, 0.3, 8, 1.7], speed: 1.0}
//   kidnaps:
//     - {t: 20, pose: [2, 1, 3.14], resume: 1}
//   camera_covers: [{t: 20, duration: 2}]   # black frames, no depth
//   lidar: {rate: 10, beams: 360, fov: 6.283185307179586}
//   camera: {enabled: true, rate: 30, height: 1.0}
//
// Units: metres, seconds, radians (SI everywhere, as in the field tables).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"

namespace locstudio {

// "scenario" section.
struct ScenarioSettings {
  std::string name = "scenario";
  int seed = 1;
  double duration_s = 60.0;
  double ground_truth_rate_hz = 100.0;
  double people_step_s = 0.05;  // people advance in steps of this length

  static const FieldTable<ScenarioSettings>& Fields();
  Status Validate() const;
};

// "world" section (flat part). Either `map` names a map_server map (loaded by
// the caller, see Simulate()) or the walls list describes the world.
struct WorldSettings {
  std::string map;                      // path, relative to the scenario file; empty = walls
  double resolution_m = 0.05;           // grid rasterized from the walls
  double margin_m = 1.0;                // free border around the walls' bounding box
  std::string appearance = "textured";  // walls outside every region (for the RGB-D camera)
  // The posters on the textured walls (the RGB-D camera's images): -1 =
  // those of the scenario's seed (as before this field existed); >= 0 =
  // those a run with scenario.seed = texture_seed sees, whatever this run's
  // seed, so runs with other seeds (a mapping tour, a second pass) see the
  // same world. The camera's seed itself: WorldTextureSeed (simulator.h).
  int texture_seed = -1;

  static const FieldTable<WorldSettings>& Fields();
  Status Validate() const;
};

// What changed about a wall since the map was made (the VACF paper's
// dynamic environment, Sec. 4.1: doors opened or closed, static obstacles
// moved): an added wall is in the world the sensors see but not in the map
// the localizers get (a door closed since, an obstacle put there); a
// removed wall is in the map but gone from the world (a door opened since,
// an obstacle taken away).
enum class WallChange { kNone, kAdded, kRemoved };

// A wall segment; its appearance is for the RGB-D camera.
struct WallSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  std::string appearance;  // "textured" / "plain"; empty = from regions / world default
  WallChange change = WallChange::kNone;
};

struct AppearanceRegion {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  std::string appearance = "textured";
};

// "robot" section (flat part).
struct RobotSettings {
  double speed_mps = 0.8;               // default cruise speed of a segment
  double max_accel_mps2 = 0.5;          // tangential acceleration and braking
  double max_lateral_accel_mps2 = 0.8;  // caps the speed on smooth turns
  std::string turn = "smooth";          // in_place: stop and rotate at waypoints; smooth: arcs
  double turn_radius_m = 0.8;           // arc radius of smooth turns (shrunk where segments are short)
  double turn_rate_rps = 0.8;           // peak yaw rate of in-place rotations
  double turn_accel_rps2 = 1.5;         // yaw acceleration of in-place rotations
  double max_smooth_turn_rad = 2.4;     // sharper corners are turned in place even in smooth mode
  bool use_start_yaw = false;           // false: start facing the second waypoint
  double start_yaw_rad = 0.0;

  static const FieldTable<RobotSettings>& Fields();
  Status Validate() const;
};

struct Waypoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double speed_mps = 0.0;  // cruise speed of the segment that ends here; 0 = robot.speed
  double pause_s = 0.0;    // stand still here (forces a stop)
};

struct PeopleGroup {
  int count = 1;
  std::string motion = "random_walk";  // "path": walk the path back and forth; "random_walk"
  std::vector<Eigen::Vector2d> path;   // motion: path
  // Where people start (random_walk): inside spawn_box if given, else within
  // `spread` of `start`.
  bool has_spawn_box = false;
  Eigen::Vector2d spawn_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d spawn_max = Eigen::Vector2d::Zero();
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double spread_m = 0.0;
  double lateral_spread_m = 0.0;  // motion: path; offset across the path, uniform in +-this
  double speed_mps = 1.2;
  double speed_sigma_mps = 0.1;  // per-person speed spread
  double radius_m = 0.25;
  double turn_sigma_rad = 0.6;  // random_walk heading diffusion, rad/sqrt(s)
};

// A stretch of time the camera's lens is covered (a hand, a jacket, the
// robot carried face down): its frames are black with no valid depth.
struct CameraCoverSpec {
  double t_s = 0.0;
  double duration_s = 0.0;
};

struct KidnapSpec {
  double t_s = 0.0;
  Pose2 pose;       // where the robot is put down (at rest)
  int resume = -1;  // waypoint index to head for afterwards; -1 = the one it was heading for
};

// "lidar" section: a planar scanner. Beam i points at -fov/2 + i * fov/(beams-1)
// (fov/beams for a full circle, so no beam is doubled).
struct LidarSettings {
  bool enabled = true;
  std::string sensor = "laser";
  double rate_hz = 10.0;
  double fov_rad = 4.71238898038469;  // 270 degrees
  int beams = 1081;
  double range_min_m = 0.06;
  double range_max_m = 30.0;
  double range_sigma_m = 0.01;       // Gaussian range noise
  double dropout_probability = 0.0;  // a beam gives no return (reported as range_max)
  double x_m = 0.0;                  // T_base_laser
  double y_m = 0.0;
  double yaw_rad = 0.0;

  static const FieldTable<LidarSettings>& Fields();
  Status Validate() const;
};

// "odometry" section: the odometry motion model of Thrun, Burgard & Fox,
// Probabilistic Robotics, Table 5.6 (alpha1: rotation from rotation,
// alpha2: rotation from translation, alpha3: translation from translation,
// alpha4: translation from rotation; variances, e.g. alpha3 = 0.01 gives a
// 10 % translation sigma).
struct OdometrySettings {
  bool enabled = true;
  double rate_hz = 50.0;
  double alpha1 = 0.002;
  double alpha2 = 0.0005;
  double alpha3 = 0.0005;
  double alpha4 = 0.0005;

  static const FieldTable<OdometrySettings>& Fields();
  Status Validate() const;
};

// "imu" section: gyro z and a 3-axis accelerometer; continuous-time noise
// densities and bias random walks as in the Kalibr IMU noise model.
struct ImuSettings {
  bool enabled = true;
  double rate_hz = 100.0;
  double gyro_noise_density = 0.0002;      // rad/s/sqrt(Hz)
  double accel_noise_density = 0.002;      // m/s^2/sqrt(Hz)
  double gyro_bias_random_walk = 0.00002;  // rad/s^2/sqrt(Hz)
  double accel_bias_random_walk = 0.0003;  // m/s^3/sqrt(Hz)
  double gravity_mps2 = 9.80665;
  double x_m = 0.0;  // T_base_imu (planar mount)
  double y_m = 0.0;
  double yaw_rad = 0.0;

  static const FieldTable<ImuSettings>& Fields();
  Status Validate() const;
};

// "camera" section: an RGB-D camera (Kinect / Xtion class) rendered from the
// world extruded to 3-D (engine/render/camera_renderer.h). Colour RGB8,
// depth 16-bit at CameraInfo::depth_scale (5000 units per metre, as TUM
// RGB-D), 0 where there is no return. Depth noise is Gaussian with
// sigma = depth_sigma_a + depth_sigma_b z^2, the quadratic growth with range
// of structured-light sensors (Khoshelham & Elberink 2012; Nguyen, Izadi &
// Lovell 2012 fit 0.0012 + 0.0019 (z - 0.4)^2 m for the Kinect).
// T_base_camera: the optical frame (z forward, x right, y down) at (x, y,
// height), turned by yaw about the base z axis and pitched down by pitch.
// The VO failure modes (engine/sim/camera_effects.h): motion blur over
// `exposure` seconds along each pixel's image-space motion, no depth where
// the viewing ray meets the surface at more than max_incidence_deg from its
// normal or the colour's intensity is below dark_level; psf_sigma softens
// the renderer's aliased (staircase) edges as a lens would, so that feature
// detectors do not find corners along straight edges. All four are off (0)
// by default, so a camera without them renders what it did before.
struct CameraSettings {
  bool enabled = false;
  std::string sensor = "camera";
  double rate_hz = 30.0;
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = -1.0;     // < 0: the image centre, (width - 1) / 2
  double cy = -1.0;     // < 0: (height - 1) / 2
  double near_m = 0.1;  // render clip planes
  double far_m = 100.0;
  double max_depth_m = 10.0;  // farther surfaces give no depth (0)
  double depth_sigma_a_m = 0.0012;
  double depth_sigma_b_per_m = 0.0019;
  double color_sigma = 2.0;        // Gaussian noise per channel, in 8-bit levels
  double psf_sigma_px = 0.0;       // lens point spread (Gaussian sigma, pixels); 0 = off
  double exposure_s = 0.0;         // shutter open time centred on the stamp; 0 = no motion blur
  double max_incidence_deg = 0.0;  // steeper viewing angles give no depth; 0 = off
  double dark_level = 0.0;         // intensities (0..255) below this give no depth; 0 = off
  double x_m = 0.1;
  double y_m = 0.0;
  double height_m = 1.0;
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  // positive looks down
  double wall_height_m = 2.5;
  double person_height_m = 1.7;
  double people_range_m = 8.0;  // ground truth counts visible people up to this distance

  static const FieldTable<CameraSettings>& Fields();
  Status Validate() const;
  double CxOrCentre() const { return cx < 0.0 ? 0.5 * (width - 1) : cx; }
  double CyOrCentre() const { return cy < 0.0 ? 0.5 * (height - 1) : cy; }
};

struct Scenario {
  ScenarioSettings settings;
  WorldSettings world;
  std::vector<WallSegment> walls;
  std::vector<AppearanceRegion> regions;
  RobotSettings robot;
  std::vector<Waypoint> waypoints;  // the first one is the start position
  std::vector<PeopleGroup> people;
  std::vector<KidnapSpec> kidnaps;
  std::vector<CameraCoverSpec> camera_covers;  // `camera_covers: [{t: 31, duration: 2}]`
  LidarSettings lidar;
  OdometrySettings odometry;
  ImuSettings imu;
  CameraSettings camera;

  // The flat sections as config views (parameter panel, overrides, params).
  std::vector<ConfigView> Views();
  // Ranges, cross-field and list checks, then the size guards; the message
  // names the bad item.
  Status Validate() const;
  // The first part alone: what the file says, before the command line's or
  // a project's overrides (which may turn the camera off or shorten the run).
  Status ValidateFields() const;
  // The second: the data the run would make stays within bounds.
  Status ValidateSize() const;
  // Total number of people over all groups.
  int PeopleCount() const;
};

// Strict reader. `file` names the source in messages ("scenario.yaml:12: ...").
// It checks the fields (ValidateFields), not the sizes: the caller applies its
// overrides, then calls Validate (Simulate does).
Expected<Scenario> ParseScenarioYaml(std::string_view text, const std::string& file);
// Reads the file; a relative world.map is made relative to the file's folder.
Expected<Scenario> LoadScenarioFile(const std::string& path);

}  // namespace locstudio
