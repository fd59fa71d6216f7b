#pragma once
// INTERNAL to engine/sim: the simulated sensors as streams that produce one
// event at a time, merged into log order (simulator.h). Each stream draws
// from its own Rng in its own sample order, so producing the events
// interleaved gives the same values as producing each stream on its own.
//
// Next() picks the stream whose next stamp is the smallest; ties go laser,
// odometry, IMU, RGB-D, ground truth (the native dataset's merge order).
// The camera renders one frame ahead: while frame k's noise is added on a
// worker thread, the calling thread renders frame k + 1 and produces the
// other streams' events up to frame k's stamp.

#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/render/gl_proc.h"
#include "engine/render/offscreen_context.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/imu_sim.h"
#include "engine/sim/lidar_sim.h"
#include "engine/sim/odometry_sim.h"
#include "engine/sim/people.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/sim/world.h"

namespace locstudio::sim_internal {

// One Rng per component, forked from the scenario's seed in a fixed order
// (append new ones last).
struct ComponentSeeds {
  std::uint64_t lidar = 0, odometry = 0, imu = 0, people = 0, camera = 0;
};
ComponentSeeds ForkSeeds(int seed);
// The camera's two seeds, forked in this order from its component seed:
// the noise, then the wall textures.
struct CameraSeeds {
  std::uint64_t noise = 0, texture = 0;
};
CameraSeeds ForkCameraSeeds(std::uint64_t camera_seed);

// The RGB-D camera as a stream, on `gl` or an OSMesa context of its own.
class CameraStream {
 public:
  static Expected<std::unique_ptr<CameraStream>> Create(const Scenario& scenario, const World& world,
                                                        const RobotMotion& motion,
                                                        const std::vector<PersonTrack>& people, std::uint64_t seed,
                                                        const GlGetProcFn* gl);
  ~CameraStream();  // waits for the frame in flight, then frees the GL objects
  CameraStream(const CameraStream&) = delete;
  CameraStream& operator=(const CameraStream&) = delete;

  bool done() const { return next_ >= stamps_.size(); }
  Timestamp next_stamp() const { return stamps_[next_]; }
  std::size_t frames() const { return stamps_.size(); }
  // The next frame (requires !done()); renders the one after it.
  Expected<RgbdFrame> Take();
  // One per frame rendered so far, in order.
  const std::vector<CameraTruth>& truth() const { return truth_; }

 private:
  CameraStream(const Scenario& scenario, const World& world, const RobotMotion& motion,
               const std::vector<PersonTrack>& people);
  // Renders frame `i` and starts its noise on a worker.
  Status Start(std::size_t i);

  const Scenario& scenario_;
  const World& world_;
  const RobotMotion& motion_;
  const std::vector<PersonTrack>& people_;
  std::vector<std::vector<double>> walked_m_;  // per person, the distance walked at each track sample
  std::vector<Timestamp> stamps_;
  std::size_t next_ = 0;
  std::vector<CameraTruth> truth_;
  // Destroyed in reverse: the frame in flight, then the camera (while its
  // context is current), then the context.
  std::unique_ptr<OffscreenContext> own_context_;
  std::unique_ptr<CameraSim> camera_;
  std::future<RgbdFrame> pending_;
};

// The mounts of the simulated sensors (unset: the sensor is disabled).
struct Mounts {
  std::optional<Pose2> T_base_laser;
  std::optional<Pose2> T_base_imu;
};

class SensorStreams {
 public:
  // The enabled sensors of `scenario` along `motion`; the people move in
  // the LiDAR and the camera. All arguments must outlive the streams.
  static Expected<std::unique_ptr<SensorStreams>> Create(const Scenario& scenario, const World& world,
                                                         const RobotMotion& motion,
                                                         const std::vector<PersonTrack>& people,
                                                         const ComponentSeeds& seeds, const GlGetProcFn* gl);

  bool done() const;
  // The next event in log order (requires !done()).
  Expected<SensorEvent> Next();
  // How far the streams are, 0..1 (by events produced).
  double Fraction() const;

  const Mounts& mounts() const { return mounts_; }
  // Empty without the camera.
  std::vector<CameraTruth> camera_truth() const;

 private:
  // One stream's sample stamps and the index of its next sample.
  struct Cursor {
    std::vector<Timestamp> stamps;
    std::size_t next = 0;
    bool done() const { return next >= stamps.size(); }
  };
  SensorStreams(const Scenario& scenario, const World& world, const RobotMotion& motion,
                const std::vector<PersonTrack>& people, const ComponentSeeds& seeds);
  LaserScan NextScan();
  Odometry NextOdometry();
  Imu NextImu();
  GroundTruthPose NextTruth();
  // Whether the scenario's camera_covers hold the lens covered at `stamp`.
  bool Covered(Timestamp stamp) const;

  const Scenario& scenario_;
  const World& world_;
  const RobotMotion& motion_;
  const std::vector<PersonTrack>& people_;
  std::optional<LidarSim> lidar_;
  std::optional<OdometrySim> odometry_;
  std::optional<ImuSim> imu_;
  std::unique_ptr<CameraStream> camera_;
  Cursor scans_, odom_, imu_samples_, truth_;
  std::size_t produced_ = 0, total_ = 0;
  Mounts mounts_;
};

}  // namespace locstudio::sim_internal
