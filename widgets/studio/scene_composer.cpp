#include "widgets/studio/scene_composer.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

std::vector<Eigen::Vector2d> Positions(const Trajectory& t) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(t.size());
  for (const auto& p : t) out.emplace_back(p.pose.translation().x(), p.pose.translation().y());
  return out;
}

// A triangle outline marking the robot (0.6 m long), closed.
RenderScene::TrajectoryLayer RobotMarker(const Pose2& T_map_base) {
  RenderScene::TrajectoryLayer layer;
  layer.name = "robot";
  layer.color = Rgba::Hex(0x111111);
  layer.width_px = 2.5f;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.4, 0.0), Eigen::Vector2d(-0.25, 0.22),
                                   Eigen::Vector2d(-0.25, -0.22), Eigen::Vector2d(0.4, 0.0)}) {
    layer.points.push_back(T_map_base * p);
  }
  return layer;
}

std::optional<Pose2> PoseAt(const Trajectory& t, Timestamp stamp) {
  if (t.empty()) return std::nullopt;
  if (auto p = t.At(stamp, InterpolationMode::kSE2)) return p->ToPose2();
  return t[t.ClosestIndex(stamp)].pose.ToPose2();
}

const LaserScan* ScanAt(const SensorLog& log, Timestamp stamp) {
  // The last scan at or before the cursor.
  std::size_t i = log.Seek(stamp + 1);
  while (i > 0) {
    --i;
    if (const auto* s = std::get_if<LaserScan>(&log[i])) return s;
    if (stamp - StampOf(log[i]) > SecondsToStamp(1.0)) break;
  }
  return nullptr;
}

// A camera outline around a keyframe marker, larger than the marker.
RenderScene::TrajectoryLayer KeyframeOutline(const Pose2& T_map_camera, std::string name, Rgba color, double scale) {
  RenderScene::TrajectoryLayer outline{std::move(name), {}, color, 2.0f};
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.55, 0.35), Eigen::Vector2d(0.55, -0.35),
                                   Eigen::Vector2d(0.0, 0.0)}) {
    outline.points.push_back(T_map_camera * (scale * p));
  }
  return outline;
}

// The keyframe markers, with outlines for the one the camera dock or the
// keyframe browser shows and for the browser's retrieved keyframes.
void AddKeyframes(const SceneInputs& in, RenderScene* scene) {
  const Workspace& ws = *in.workspace;
  scene->keyframes.reserve(ws.keyframes.size());
  for (const KeyframeMarker& k : ws.keyframes) {
    scene->keyframes.push_back(k.T_map_camera);
    const bool shown =
        k.library_index >= 0 ? k.library_index == in.selected_library_keyframe : k.stamp == in.highlighted_keyframe;
    if (shown)
      scene->trajectories.push_back(KeyframeOutline(k.T_map_camera, "keyframe shown", Rgba::Hex(0x111111), 1.0));
  }
  for (int r : in.retrieved_keyframes) {
    const auto k = std::find_if(ws.keyframes.begin(), ws.keyframes.end(),
                                [r](const KeyframeMarker& m) { return m.library_index == r; });
    if (k == ws.keyframes.end()) continue;
    scene->trajectories.push_back(KeyframeOutline(k->T_map_camera, "retrieved keyframes", Rgba::Hex(0xd62728), 1.3));
  }
}

// The OctoMap's voxels (copied only when they are not the ones the scene
// holds: a cursor move recomposes the scene, and a map has many voxels).
void SetVoxels(const std::vector<RenderScene::Voxel>& voxels, RenderScene* scene) {
  const auto same = [](const RenderScene::Voxel& a, const RenderScene::Voxel& b) {
    return a.center == b.center && a.size_m == b.size_m;
  };
  if (scene->voxels.size() == voxels.size() &&
      (voxels.empty() || (same(scene->voxels.front(), voxels.front()) && same(scene->voxels.back(), voxels.back())))) {
    return;
  }
  scene->voxels = voxels;
}

}  // namespace

std::vector<std::uint32_t> ShownRunColors(const Workspace* ws, const std::vector<const RunRecord*>& runs) {
  std::vector<std::string> names;
  if (ws != nullptr && ws->session) {
    for (const PipelineSpec& p : ws->pipelines()) names.push_back(p.name);
  }
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return runs[a]->id < runs[b]->id; });
  std::vector<std::size_t> preferred;
  for (std::size_t i : order) preferred.push_back(PipelineSlot(names, runs[i]->pipeline));
  const std::vector<std::size_t> slots = AssignRunSlots(preferred);
  std::vector<std::uint32_t> out(runs.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[order[k]] = RunRgb(slots[k]);
  return out;
}

void ComposeScene(const SceneInputs& in, RenderScene* scene) {
  scene->trajectories.clear();
  scene->gt_points.clear();
  scene->particles.clear();
  scene->scan.reset();
  scene->keyframes.clear();
  scene->people.clear();
  scene->cell_layers.clear();
  scene->legend = true;
  scene->grid = in.layers.grid ? in.display_grid : nullptr;
  scene->grid_version = in.grid_version;
  if (in.workspace == nullptr) return;
  const Workspace& ws = *in.workspace;
  if (in.cell_layers != nullptr) scene->cell_layers = *in.cell_layers;

  if (in.layers.ground_truth && !ws.ground_truth().empty()) {
    scene->trajectories.push_back({"ground truth", Positions(ws.ground_truth()), Rgba::Hex(kGroundTruthRgb), 2.0f});
  }
  if (in.layers.trajectories) {
    const std::vector<std::uint32_t> colors = ShownRunColors(in.workspace, in.runs);
    for (std::size_t i = 0; i < in.runs.size(); ++i) {
      const RunRecord* r = in.runs[i];
      if (!r->result) continue;
      // A run over seeds draws its first seed's trajectory, and says so.
      const std::string seed = r->isSeedGroup() ? " seed " + std::to_string(r->seed_runs.front()->seed) : "";
      scene->trajectories.push_back({r->pipeline + " #" + std::to_string(r->id) + seed,
                                     Positions(r->result->trajectory), Rgba::Hex(colors[i]), 2.0f});
    }
  }
  const RunRecord* primary = in.runs.empty() ? nullptr : in.runs.front();
  if (in.layers.gt_points) {
    for (std::size_t i = 0; i < ws.gt_points.size(); ++i) {
      const GroundTruthPoint& p = ws.gt_points[i];
      RenderScene::GtPointLayer g;
      g.label = p.name.empty() ? "P" + std::to_string(i + 1) : p.name;
      g.gt = {p.x_m, p.y_m};
      if (p.has_yaw) g.yaw = p.yaw_rad;
      if (primary && primary->gt_points) {
        const auto& errs = primary->gt_points->points;
        if (i < errs.size() && errs[i].matched) g.estimate = Eigen::Vector2d(errs[i].est_x_m, errs[i].est_y_m);
      }
      scene->gt_points.push_back(std::move(g));
    }
  }

  if (in.layers.keyframes) AddKeyframes(in, scene);
  SetVoxels(in.layers.voxels ? ws.octomap_voxels : std::vector<RenderScene::Voxel>{}, scene);

  // At the cursor.
  std::optional<Pose2> robot;
  if (primary && primary->result) robot = PoseAt(primary->result->trajectory, in.cursor);
  if (!robot) robot = PoseAt(ws.ground_truth(), in.cursor);
  if (robot) scene->trajectories.push_back(RobotMarker(*robot));

  if (in.layers.particles && primary && primary->result && !primary->result->snapshots.empty()) {
    const auto& snaps = primary->result->snapshots;
    auto it = std::lower_bound(snaps.begin(), snaps.end(), in.cursor,
                               [](const ParticleSnapshot& s, Timestamp t) { return s.stamp < t; });
    if (it == snaps.end()) --it;
    if (it != snaps.begin() && std::llabs(std::prev(it)->stamp - in.cursor) < std::llabs(it->stamp - in.cursor)) --it;
    scene->particles.reserve(it->particles.size());
    for (const PoseSample& p : it->particles) scene->particles.push_back({p.pose, static_cast<float>(p.weight)});
  }
  if (in.layers.scan && robot && ws.log) {
    if (const LaserScan* s = ScanAt(*ws.log, in.cursor)) {
      RenderScene::Scan scan;
      scan.T_map_laser = *robot * s->T_base_laser;
      scan.points_laser.reserve(s->ranges_m.size());
      for (std::size_t b = 0; b < s->ranges_m.size(); ++b) {
        const float r = s->ranges_m[b];
        if (!(r > s->range_min_m && r < s->range_max_m)) continue;
        const float a = s->AngleOf(b);
        scan.points_laser.emplace_back(r * std::cos(a), r * std::sin(a));
      }
      scene->scan = std::move(scan);
    }
  }
  if (in.layers.people && !ws.people().empty()) {
    const double t = StampToSeconds(in.cursor - ws.StartStamp());
    for (const PersonTrack& p : ws.people()) scene->people.push_back({p.PositionAt(t), p.radius_m});
  }
}

}  // namespace locstudio
