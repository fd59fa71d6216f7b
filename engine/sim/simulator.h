#pragma once
// The 2-D simulator: a Scenario in, a stream of sensor events out (LiDAR
// scans, wheel odometry, IMU, RGB-D frames, ground-truth poses) with the
// scenario as the log's params, plus the ground truth a log cannot carry:
// people tracks, kidnap events and the world grid. Nothing touches the disk.
//
// SimulateToSink hands each event to a sink as soon as it is produced, in
// log order, and keeps none of them: memory stays flat however long the run
// (the motion plan, the people's tracks, the sample stamps and one camera
// frame in flight are all it holds). engine/io's NativeDatasetStreamWriter
// is such a sink: it appends the events to a dataset folder as they come.
// Simulate is SimulateToSink with a sink that appends to an in-memory
// SensorLog (the studio, Session, the tests).
//
// Deterministic: the same scenario gives the same events bit for bit (camera
// images included), whichever sink takes them. The seed is forked in a
// fixed order into one Rng per component (LiDAR, odometry, IMU, people,
// camera), so e.g. adding people leaves the LiDAR noise and the odometry
// drift unchanged, and a scenario without the camera gives the same streams
// as before the camera existed.
//
// The RGB-D camera (scenario `camera`, camera_sim.h) renders with OpenGL:
// on the context the caller makes current and passes as `gl`, or, without
// one, on an OSMesa OffscreenContext the simulator creates (and makes
// current on the calling thread) for the run. When none can be made, an
// enabled camera is an error that says so. Each frame's noise is added on a
// worker thread while the next frame renders.
//
// Log order: by stamp; events with equal stamps are ordered laser, odometry,
// IMU, RGB-D, ground truth (the native dataset's merge order, so a written
// log reads back the same).

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/render/gl_proc.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sim/people.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/world.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// Ground truth of one camera frame.
struct CameraTruth {
  Timestamp stamp = 0;
  int visible_people = 0;  // CameraSim::CountVisible
};

struct SimulationResult {
  SensorLog log;  // SimulateToSink: the metadata only (name, params, extrinsics, camera), no events
  std::vector<PersonTrack> people;
  std::vector<KidnapEvent> kidnaps;
  // The map a localizer gets: the walls rasterized as they were when the
  // map was made (without the added walls, with the removed ones:
  // BuildMapGrid), or the given map.
  OccupancyGrid world_grid;
  std::vector<WallSegment>
      walls;  // the world's, with resolved appearance (for the RGB-D camera); empty for grid worlds
  // One per RgbdFrame, in order. Also in log.params["sim.camera.visible_people"]
  // as a comma-separated list, so a written dataset keeps it (docs/formats.md).
  std::vector<CameraTruth> camera_truth;
};

// The world of a scenario: its walls, or `map` when the scenario names a map
// (engine/sim does not read files: the caller loads world.map, e.g. with
// engine/io's map_server reader, and passes it).
// Its walls are those the sensors see: all but the removed ones.
Expected<World> BuildWorld(const Scenario& scenario, const OccupancyGrid* map = nullptr);

// The map of `scenario` as it was before its changes (WallChange): all walls
// but the added ones, rasterized like the world; the world's own grid when
// nothing changed or the world is a grid.
Expected<OccupancyGrid> BuildMapGrid(const Scenario& scenario, const World& world);

// Takes each camera frame as soon as it is complete, in frame order, on the
// thread that called Simulate, before it goes into the log (Simulate only). It may replace
// the frame (e.g. by one that loads its images from files it is writing,
// engine/io's NativeDatasetFrameWriter), so a long run need not hold every
// image in memory, and writing overlaps with rendering. An error stops the
// simulation and is its result.
using CameraFrameSink = std::function<Status(RgbdFrame* frame)>;

// Takes each event as soon as it is produced, in log order, on the thread
// that called SimulateToSink. An error stops the simulation and is its
// result.
using SensorEventSink = std::function<Status(SensorEvent&& event)>;

// `gl`: the GL context current on this thread for the camera (null: make
// an OSMesa one when the camera is enabled). The result's log holds the
// metadata only; the events went to `sink`.
Expected<SimulationResult> SimulateToSink(const Scenario& scenario, const SensorEventSink& sink,
                                          const OccupancyGrid* map = nullptr, const ProgressFn& progress = {},
                                          const CancelToken* cancel = nullptr, const GlGetProcFn* gl = nullptr);

// SimulateToSink into the result's log. `frame_sink`: see above (empty: the
// frames stay in memory).
Expected<SimulationResult> Simulate(const Scenario& scenario, const OccupancyGrid* map = nullptr,
                                    const ProgressFn& progress = {}, const CancelToken* cancel = nullptr,
                                    const GlGetProcFn* gl = nullptr, const CameraFrameSink& frame_sink = {});

// The seed the RGB-D camera's wall textures (the posters) are drawn from:
// that of the camera's component seed forked from scenario.seed, or from
// world.texture_seed when that is >= 0 (scenario.h). Two runs with the
// same value see the same posters.
std::uint64_t WorldTextureSeed(const Scenario& scenario);

// The sample stamps of a stream at `rate_hz` over [0, duration_s]:
// round(k * 1e9 / rate) ns for k = 0, 1, ...
std::vector<Timestamp> SampleStamps(double rate_hz, double duration_s);

}  // namespace locstudio
