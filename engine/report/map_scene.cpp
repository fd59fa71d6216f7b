// A session's map, trajectories and one moment of a run as a RenderScene.

#include "engine/report/map_scene.h"

#include <cmath>
#include <optional>

#include "engine/core/parse.h"
#include "engine/render/render_to_image.h"

namespace locstudio {

namespace {

std::vector<Eigen::Vector2d> Points(const Trajectory& t) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(t.size());
  for (const auto& p : t) out.emplace_back(p.pose.translation().x(), p.pose.translation().y());
  return out;
}

// The last laser scan at or before `stamp` (the first one when all are
// later), read from the log's start; none when the log cannot be read.
std::optional<LaserScan> ScanAt(const LogSource& log, Timestamp stamp) {
  auto stream = log.Open();
  if (!stream.ok()) return std::nullopt;
  std::optional<LaserScan> best;
  while (const SensorEvent* e = (*stream)->Next()) {
    const auto* s = std::get_if<LaserScan>(e);
    if (s == nullptr) continue;
    if (s->stamp > stamp && best) break;
    best = *s;
  }
  if (!(*stream)->status().ok()) return std::nullopt;
  return best;
}

}  // namespace

std::vector<Pose2> KeyframeGlyphs(const HybridMap& map) {
  std::vector<Pose2> out;
  out.reserve(map.keyframes.size());
  for (const Keyframe& k : map.keyframes) {
    const Pose3 camera = k.T_map_camera();
    // The optical axis (camera +z) projected on the floor gives the heading.
    const Eigen::Vector3d axis = camera.rotationMatrix().col(2);
    const double yaw = std::hypot(axis.x(), axis.y()) > 1e-9 ? std::atan2(axis.y(), axis.x()) : camera.Yaw();
    out.emplace_back(camera.translation().x(), camera.translation().y(), yaw);
  }
  return out;
}

Expected<MapLayers> MapLayers::Parse(const std::string& list) {
  MapLayers l;
  l.grid = l.trajectories = l.gt_points = l.keyframes = false;
  for (std::string_view item : SplitFields(list, ',')) {
    item = TrimWhitespace(item);
    if (item == "grid") {
      l.grid = true;
    } else if (item == "trajectories") {
      l.trajectories = true;
    } else if (item == "gt_points") {
      l.gt_points = true;
    } else if (item == "particles") {
      l.particles = true;
    } else if (item == "scan") {
      l.scan = true;
    } else if (item == "people") {
      l.people = true;
    } else if (item == "keyframes") {
      l.keyframes = true;
    } else if (!item.empty()) {
      return InvalidArgument("--layers: unknown layer '" + std::string(item) +
                             "' (expected grid, trajectories, gt_points, particles, scan, people, keyframes)");
    }
  }
  return l;
}

RenderScene BuildMapScene(const Session& session, const std::vector<const PipelineRun*>& runs,
                          const MapSceneOptions& options) {
  RenderScene scene;
  scene.title = options.title;
  scene.view = options.view;
  scene.fit_view = true;
  const MapLayers& layers = options.layers;
  if (layers.grid && session.map()) scene.grid = session.map().get();
  if (layers.keyframes && session.hybrid_map()) scene.keyframes = KeyframeGlyphs(*session.hybrid_map());
  if (layers.trajectories) {
    if (!session.ground_truth().empty()) {
      scene.trajectories.push_back({"ground truth", Points(session.ground_truth()), Rgba::Hex(kGroundTruthRgb), 3.0f});
    }
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (runs[i] == nullptr) continue;
      // Run i is the project's i-th pipeline entry: its slot (engine/plot/palette.h).
      const Rgba color = Rgba::Hex(RunRgb(i));
      scene.trajectories.push_back({runs[i]->spec.name, Points(runs[i]->run.trajectory), color, 2.0f});
    }
  }
  if (layers.gt_points) {
    const PipelineRun* err = options.error_run >= 0 && options.error_run < static_cast<int>(runs.size())
                                 ? runs[static_cast<std::size_t>(options.error_run)]
                                 : nullptr;
    const GtPointsResult* errors =
        err != nullptr && err->evaluation && err->evaluation->gt_points ? &*err->evaluation->gt_points : nullptr;
    for (std::size_t i = 0; i < session.gt_points().size(); ++i) {
      const GroundTruthPoint& p = session.gt_points()[i];
      RenderScene::GtPointLayer layer;
      layer.label = p.name;
      layer.gt = Eigen::Vector2d(p.x_m, p.y_m);
      if (p.has_yaw) layer.yaw = p.yaw_rad;
      if (errors != nullptr && i < errors->points.size() && errors->points[i].matched) {
        layer.estimate = Eigen::Vector2d(errors->points[i].est_x_m, errors->points[i].est_y_m);
      }
      scene.gt_points.push_back(layer);
    }
  }
  const Timestamp start = session.info().log_start;
  const Timestamp at = options.time_s ? start + SecondsToStamp(*options.time_s) : session.info().log_end;
  const PipelineRun* first = nullptr;
  for (const auto* r : runs) first = first != nullptr ? first : r;
  if (layers.particles && first != nullptr && !first->run.snapshots.empty()) {
    const ParticleSnapshot* best = &first->run.snapshots.front();
    for (const auto& s : first->run.snapshots) {
      if (std::llabs(s.stamp - at) < std::llabs(best->stamp - at)) best = &s;
    }
    for (const auto& p : best->particles) scene.particles.push_back({p.pose, static_cast<float>(p.weight)});
  }
  if (layers.scan) {
    if (const std::optional<LaserScan> scan = ScanAt(*session.log_source(), at)) {
      // At the run's estimate when there is one, else at the ground truth.
      std::optional<Pose3> base;
      if (first != nullptr && !first->run.trajectory.empty()) {
        base = first->run.trajectory[first->run.trajectory.ClosestIndex(scan->stamp)].pose;
      } else if (!session.ground_truth().empty()) {
        base = session.ground_truth()[session.ground_truth().ClosestIndex(scan->stamp)].pose;
      }
      if (base) {
        RenderScene::Scan s;
        s.T_map_laser = base->ToPose2() * scan->T_base_laser;
        for (std::size_t b = 0; b < scan->ranges_m.size(); ++b) {
          const float r = scan->ranges_m[b];
          if (!std::isfinite(r) || r <= scan->range_min_m || r >= scan->range_max_m) continue;
          const float a = scan->AngleOf(b);
          s.points_laser.emplace_back(r * std::cos(a), r * std::sin(a));
        }
        scene.scan = std::move(s);
      }
    }
  }
  if (layers.people) {
    const double t_s = StampToSeconds(at - start);
    for (const auto& person : session.people()) scene.people.push_back({person.PositionAt(t_s), person.radius_m});
  }
  return scene;
}

Expected<Image> RenderMapImage(const Session& session, const std::vector<const PipelineRun*>& runs,
                               const MapSceneOptions& options, int width_px, int height_px) {
  RenderScene scene = BuildMapScene(session, runs, options);
  if (scene.view == RenderScene::ViewMode::k2D && (!scene.trajectories.empty() || !scene.gt_points.empty())) {
    // Frame the robot's path, not the whole grid: a map built from long
    // scans reaches far beyond where the robot went.
    RenderScene content = scene;
    content.grid = nullptr;
    scene.view_2d = FitView2D(content, width_px, height_px, 40);
    scene.fit_view = false;
  }
  return RenderToImage(scene, width_px, height_px);
}

}  // namespace locstudio
