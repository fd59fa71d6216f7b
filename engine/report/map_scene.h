#pragma once
// The map of a session as a RenderScene: the grid, the keyframes of an
// .lsmap map, the ground truth and each run's trajectory, the ground-truth
// points (with the error vector of one run), and at one moment the
// particles, the laser scan and the people.
// Used by the report's map renders and by `locstudio-batch render`.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/session.h"
#include "engine/render/render_scene.h"
#include "engine/sensors/image.h"

namespace locstudio {

struct MapLayers {
  bool grid = true;
  bool trajectories = true;
  bool gt_points = true;
  bool particles = false;
  bool scan = false;
  bool people = false;
  bool keyframes = true;  // the .lsmap's keyframes (camera glyphs at T_map_base) when the map has them

  // "grid,trajectories,gt_points,particles,scan,people,keyframes" (any subset, any order).
  static Expected<MapLayers> Parse(const std::string& list);
};

struct MapSceneOptions {
  MapLayers layers;
  std::string title;
  // The moment the particles, scan and people show; nullopt = the log's end.
  std::optional<double> time_s;  // seconds since the log's start
  // GT-point error vectors of this run (index into `runs`); -1 = none.
  int error_run = -1;
  RenderScene::ViewMode view = RenderScene::ViewMode::k2D;
};

// `runs` may hold null entries (skipped). The scene borrows the session's grid.
RenderScene BuildMapScene(const Session& session, const std::vector<const PipelineRun*>& runs,
                          const MapSceneOptions& options);

// The keyframe layer of a hybrid map: each keyframe's camera pose
// (T_map_base * T_base_camera) on the floor plane, facing along the
// camera's optical axis.
std::vector<Pose2> KeyframeGlyphs(const HybridMap& map);

// BuildMapScene rendered offscreen (OSMesa) to an RGB image.
Expected<Image> RenderMapImage(const Session& session, const std::vector<const PipelineRun*>& runs,
                               const MapSceneOptions& options, int width_px, int height_px);

}  // namespace locstudio
