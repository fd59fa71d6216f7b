#pragma once
// The hybrid map's OctoMap (section 4 of "A Study of Sensor-Fusion
// Mechanism for Mobile Robot Global Localization", Chen et al.: the map
// "models the environment geometrically" beside the keyframe library; the
// paper builds it with OctoMap from the RGB-D frames and leaves the details
// open). For each depth image taken at a known pose:
//
//  1. every pixel_stride-th pixel (rows and columns) with a valid depth z
//     (0 = none) is back-projected through the pinhole model,
//       X = (u - cx) z / fx, Y = (v - cy) z / fy, Z = z,
//     and moved into the map frame with T_map_base * T_base_camera;
//  2. the cloud is thinned by a PCL VoxelGrid filter (one centroid per
//     filter_leaf cube, aligned to the map origin like the octree's cells);
//  3. it is inserted into an octomap::OcTree with the camera's optical
//     centre as the sensor origin (OcTree::insertPointCloud): the end cells
//     are hits, the cells each ray crosses are misses, so free space is
//     cleared; a reading farther than max_range clears free space up to
//     max_range and is no hit; the inserts update the leaves only
//     (OctoMap's lazy_eval) and the inner nodes are computed once at the
//     end: the same tree, about a third less time (bench_octomap);
//  4. after the last image the tree is pruned and written as an OctoMap
//     binary tree (.bt bytes, OcTree::writeBinary, maps/octomap_voxels.h
//     describes the format) for HybridMap::octomap_bt.
//
// Choices where the paper is silent, and why:
//  - max_range 5 m: the depth noise of Kinect-class cameras grows as
//    a + b z^2 (engine/sim/camera_sim.h); at 5 m it is about 5 cm, one
//    voxel of the default resolution; farther readings smear walls.
//  - the sensor model (hit 0.7, miss 0.4, clamping 0.12 / 0.97) is
//    OctoMap's own default, the same numbers as our 2-D grid mapper
//    (engine/mapping/grid_mapper.h).
//  - source "keyframes" inserts the keyframe library's depth images (the
//    frames the map already keeps, so the OctoMap and the library agree);
//    "frames" inserts every frame_stride-th camera frame of the log that
//    has a pose, for a denser map when the library is sparse or off.
//
// PCL and OctoMap stay in octomap_builder.cpp.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sensors/sensor_types.h"
#include "maps/keyframe.h"

namespace locstudio {

struct OctomapConfig {
  double resolution_m = 0.05;        // leaf size of the octree
  double filter_leaf_m = 0.05;       // PCL VoxelGrid leaf; 0 = no filter
  double min_depth_m = 0.1;          // nearer readings are dropped (sensor dead zone)
  double max_range_m = 5.0;          // farther readings clear free space up to here, no hit
  int pixel_stride = 4;              // every n-th pixel of every n-th row
  std::string source = "keyframes";  // "keyframes" or "frames"
  int frame_stride = 1;              // source frames: every n-th camera frame with a pose
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  double occupied_thresh = 0.5;  // a leaf with p >= this is occupied
  // Extrinsics entry of the camera (source frames): T_base_camera.
  std::string camera_sensor = "camera";

  static const FieldTable<OctomapConfig>& Fields();
  Status Validate() const;
};

struct OctomapResult {
  std::string bt;  // the .bt bytes (HybridMap::octomap_bt)
  double resolution_m = 0.0;
  std::size_t images = 0;           // depth images inserted
  std::size_t points = 0;           // sampled pixels with a valid depth
  std::size_t points_inserted = 0;  // after the voxel filter
  std::size_t nodes = 0;            // nodes of the pruned tree
  std::size_t occupied_leaves = 0;
  std::size_t free_leaves = 0;
  double occupied_volume_m3 = 0.0;
};

// One tree, fed image by image (the functions below use it; tools that
// have their own images can too).
class OctomapBuilder {
 public:
  // Errors: an invalid config (naming the field).
  static Expected<OctomapBuilder> Create(const OctomapConfig& config);
  OctomapBuilder(OctomapBuilder&&) noexcept;
  OctomapBuilder& operator=(OctomapBuilder&&) noexcept;
  ~OctomapBuilder();

  // `depth`: 16-bit (camera.depth_scale units per metre) or float metres,
  // camera.width x camera.height. Errors name what is wrong with it.
  Status Insert(const Image& depth, const CameraInfo& camera, const Pose3& T_map_camera);
  // Prunes and writes the tree; the builder is empty afterwards.
  Expected<OctomapResult> Finish();

 private:
  struct Impl;
  explicit OctomapBuilder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The keyframe library's depth images (source "keyframes"). Errors: a
// depth PNG that does not decode (naming the keyframe), kCancelled.
Expected<OctomapResult> BuildOctomap(const std::vector<Keyframe>& keyframes, const OctomapConfig& config,
                                     const ProgressFn& progress = {}, const CancelToken* cancel = nullptr);

// The log's camera frames at the poses of `T_map_base` (source "frames";
// frames outside the trajectory are skipped). Errors: a log without a
// camera or its extrinsics, an unreadable image, no frame with a pose,
// kCancelled.
Expected<OctomapResult> BuildOctomap(const LogSource& log, const Trajectory& T_map_base, const OctomapConfig& config,
                                     const ProgressFn& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace locstudio
