// The only file that includes PCL and OctoMap's tree (octomap_builder.h).

#include "engine/mapping/octomap_builder.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include "engine/core/time.h"
#include "maps/octomap_voxels.h"

namespace locstudio {
namespace {

// Step 1: the sampled pixels with a valid depth, in the map frame.
Status BackProject(const Image& depth, const CameraInfo& camera, const Pose3& T_map_camera, const OctomapConfig& config,
                   pcl::PointCloud<pcl::PointXYZ>* cloud) {
  if (depth.channels != 1 || (depth.type != PixelType::kU16 && depth.type != PixelType::kF32)) {
    return InvalidArgument("octomap: the depth image is not 16-bit or float single-channel");
  }
  if (depth.width != camera.width || depth.height != camera.height) {
    return InvalidArgument("octomap: the depth image is " + std::to_string(depth.width) + "x" +
                           std::to_string(depth.height) + ", the camera " + std::to_string(camera.width) + "x" +
                           std::to_string(camera.height));
  }
  if (!(camera.fx > 0.0) || !(camera.fy > 0.0) || (depth.type == PixelType::kU16 && !(camera.depth_scale > 0.0))) {
    return InvalidArgument("octomap: the camera's fx, fy and depth_scale must be positive");
  }
  const Eigen::Matrix3d R = T_map_camera.rotationMatrix();
  const Eigen::Vector3d t = T_map_camera.translation();
  const double unit = depth.type == PixelType::kU16 ? 1.0 / camera.depth_scale : 1.0;
  const std::size_t bpp = depth.type == PixelType::kU16 ? 2 : 4;
  for (int v = 0; v < depth.height; v += config.pixel_stride) {
    const std::uint8_t* row = depth.data.data() + static_cast<std::size_t>(v) * depth.width * bpp;
    for (int u = 0; u < depth.width; u += config.pixel_stride) {
      double z = 0.0;
      if (depth.type == PixelType::kU16) {
        std::uint16_t raw = 0;
        std::memcpy(&raw, row + 2 * static_cast<std::size_t>(u), sizeof raw);
        z = raw * unit;
      } else {
        float f = 0.0f;
        std::memcpy(&f, row + 4 * static_cast<std::size_t>(u), sizeof f);
        z = std::isfinite(f) ? static_cast<double>(f) : 0.0;
      }
      if (!(z >= config.min_depth_m)) continue;  // 0 = no reading
      const Eigen::Vector3d p_camera((u - camera.cx) * z / camera.fx, (v - camera.cy) * z / camera.fy, z);
      const Eigen::Vector3d p = R * p_camera + t;
      cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    }
  }
  return Status::Ok();
}

}  // namespace

const FieldTable<OctomapConfig>& OctomapConfig::Fields() {
  using C = OctomapConfig;
  static const auto table =
      FieldTable<C>()
          .Double("resolution", &C::resolution_m, "m", 0.005, 10.0, "leaf size of the octree")
          .Double("filter_leaf", &C::filter_leaf_m, "m", 0.0, 10.0,
                  "PCL voxel-grid filter leaf size applied to each image's cloud (0 = no filter)")
          .Double("min_depth", &C::min_depth_m, "m", 0.0, 100.0, "nearer depth readings are dropped")
          .Double("max_range", &C::max_range_m, "m", 0.1, 100.0,
                  "farther readings clear free space up to here and are no hit")
          .Int("pixel_stride", &C::pixel_stride, "px", 1, 64, "use every n-th pixel of every n-th row")
          .Choice("source", &C::source, {"keyframes", "frames"},
                  "depth images of the keyframe library, or every frame_stride-th camera frame of the log")
          .Int("frame_stride", &C::frame_stride, "", 1, 100000, "source frames: every n-th camera frame with a pose")
          .Double("prob_hit", &C::prob_hit, "", 0.5, 0.999, "occupancy probability of a reading's end cell")
          .Double("prob_miss", &C::prob_miss, "", 0.001, 0.5, "occupancy probability of a cell a ray crosses")
          .Double("clamp_min", &C::clamp_min, "", 0.001, 0.5, "lowest probability a cell keeps")
          .Double("clamp_max", &C::clamp_max, "", 0.5, 0.999, "highest probability a cell keeps")
          .Double("occupied_thresh", &C::occupied_thresh, "", 0.001, 0.999,
                  "probability at or above which a leaf is occupied")
          .String("camera_sensor", &C::camera_sensor, "extrinsics entry of the camera in the log (source frames)");
  return table;
}

Status OctomapConfig::Validate() const {
  if (clamp_min >= clamp_max) return InvalidArgument("clamp_min: must be below clamp_max");
  if (min_depth_m >= max_range_m) return InvalidArgument("min_depth: must be below max_range");
  if (camera_sensor.empty()) return InvalidArgument("camera_sensor: empty (name the camera's extrinsics entry)");
  return Status::Ok();
}

struct OctomapBuilder::Impl {
  OctomapConfig config;
  std::unique_ptr<octomap::OcTree> tree;
  OctomapResult stats;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::PointXYZ> filtered;
  octomap::Pointcloud scan;

  void NewTree() {
    tree = std::make_unique<octomap::OcTree>(config.resolution_m);
    tree->setProbHit(config.prob_hit);
    tree->setProbMiss(config.prob_miss);
    tree->setClampingThresMin(config.clamp_min);
    tree->setClampingThresMax(config.clamp_max);
    tree->setOccupancyThres(config.occupied_thresh);
  }
};

OctomapBuilder::OctomapBuilder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OctomapBuilder::OctomapBuilder(OctomapBuilder&&) noexcept = default;
OctomapBuilder& OctomapBuilder::operator=(OctomapBuilder&&) noexcept = default;
OctomapBuilder::~OctomapBuilder() = default;

Expected<OctomapBuilder> OctomapBuilder::Create(const OctomapConfig& config) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "octomap"));
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->NewTree();
  return OctomapBuilder(std::move(impl));
}

Status OctomapBuilder::Insert(const Image& depth, const CameraInfo& camera, const Pose3& T_map_camera) {
  Impl& m = *impl_;
  // Step 1.
  m.cloud->clear();
  LS_RETURN_IF_ERROR(BackProject(depth, camera, T_map_camera, m.config, m.cloud.get()));
  m.stats.points += m.cloud->size();
  ++m.stats.images;
  if (m.cloud->empty()) return Status::Ok();
  // Step 2.
  const pcl::PointCloud<pcl::PointXYZ>* points = m.cloud.get();
  if (m.config.filter_leaf_m > 0.0) {
    pcl::VoxelGrid<pcl::PointXYZ> filter;
    const auto leaf = static_cast<float>(m.config.filter_leaf_m);
    filter.setLeafSize(leaf, leaf, leaf);
    filter.setInputCloud(m.cloud);
    filter.filter(m.filtered);
    points = &m.filtered;
  }
  // Step 3.
  m.scan.clear();
  m.scan.reserve(points->size());
  for (const pcl::PointXYZ& p : points->points) m.scan.push_back(p.x, p.y, p.z);
  m.stats.points_inserted += m.scan.size();
  const Eigen::Vector3d o = T_map_camera.translation();
  m.tree->insertPointCloud(
      m.scan, octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())),
      m.config.max_range_m, /*lazy_eval=*/true);
  return Status::Ok();
}

Expected<OctomapResult> OctomapBuilder::Finish() {
  Impl& m = *impl_;
  // Step 4. writeBinary turns the leaves to their maximum likelihood and prunes again.
  m.tree->updateInnerOccupancy();  // the inserts ran lazily (leaves only)
  m.tree->prune();
  std::ostringstream out;
  if (!m.tree->writeBinary(out)) return IoError("octomap: writing the binary tree failed");
  OctomapResult r = std::move(m.stats);
  r.bt = std::move(out).str();
  r.resolution_m = m.config.resolution_m;
  LS_ASSIGN_OR_RETURN(const OctomapVoxels voxels, ReadOctomapVoxels(r.bt, "octomap (as written)"));
  r.nodes = voxels.nodes;
  r.occupied_leaves = voxels.occupied.size();
  r.free_leaves = voxels.free_leaves;
  for (const OctomapVoxel& v : voxels.occupied) r.occupied_volume_m3 += v.size_m * v.size_m * v.size_m;
  m.stats = OctomapResult{};
  m.NewTree();
  return r;
}

Expected<OctomapResult> BuildOctomap(const std::vector<Keyframe>& keyframes, const OctomapConfig& config,
                                     const ProgressFn& progress, const CancelToken* cancel) {
  LS_ASSIGN_OR_RETURN(OctomapBuilder builder, OctomapBuilder::Create(config));
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    if (cancel != nullptr && cancel->cancelled()) return Cancelled("octomap: cancelled");
    const Keyframe& k = keyframes[i];
    auto depth = DecodeDepth(k);
    if (!depth.ok()) {
      return DataError("octomap: keyframe " + std::to_string(k.id) + ": " + depth.status().message());
    }
    Status s = builder.Insert(*depth, k.camera, k.T_map_camera());
    if (!s.ok()) return DataError("octomap: keyframe " + std::to_string(k.id) + ": " + s.message());
    ReportProgress(progress, static_cast<double>(i + 1) / static_cast<double>(keyframes.size()), "octomap");
  }
  ReportProgress(progress, 1.0, "octomap");
  return builder.Finish();
}

Expected<OctomapResult> BuildOctomap(const LogSource& log, const Trajectory& T_map_base, const OctomapConfig& config,
                                     const ProgressFn& progress, const CancelToken* cancel) {
  LS_ASSIGN_OR_RETURN(OctomapBuilder builder, OctomapBuilder::Create(config));
  const SensorLogInfo& info = log.info();
  if (!info.has_camera) return InvalidArgument("octomap: the log has no camera");
  LS_ASSIGN_OR_RETURN(const Pose3 T_base_camera, info.ExtrinsicsOf(config.camera_sensor, "octomap.camera_sensor"));
  LS_ASSIGN_OR_RETURN(auto stream, log.Open());
  std::size_t with_pose = 0;
  while (const SensorEvent* e = stream->Next()) {
    const auto* frame = std::get_if<RgbdFrame>(e);
    if (frame == nullptr) continue;
    if (cancel != nullptr && cancel->cancelled()) return Cancelled("octomap: cancelled");
    const std::optional<Pose3> T = T_map_base.At(frame->stamp);
    if (!T) continue;
    if (with_pose++ % static_cast<std::size_t>(config.frame_stride) != 0) continue;
    LS_ASSIGN_OR_RETURN(auto depth, frame->Depth());
    Status s = builder.Insert(*depth, info.camera, *T * T_base_camera);
    if (!s.ok()) return DataError("octomap: frame at " + FormatSeconds(frame->stamp) + " s: " + s.message());
    ReportProgress(progress, stream->Fraction(), "octomap");
  }
  LS_RETURN_IF_ERROR(stream->status());
  if (with_pose == 0) return NotFound("octomap: no camera frame of the log has a pose");
  ReportProgress(progress, 1.0, "octomap");
  return builder.Finish();
}

}  // namespace locstudio
