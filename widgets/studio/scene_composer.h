#pragma once
// Builds the RenderScene the map view shows from the workspace, the runs on
// display and the timeline cursor (Qt-free): the grid, each run's
// trajectory, the ground truth, GT points with the primary run's error
// vectors, the camera keyframes, the analysis layers (error heat map, map
// changes), and at the cursor the robot, the nearest particle snapshot, the
// scan and the people.

#include <cstdint>
#include <vector>

#include "engine/render/render_scene.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

struct LayerFlags {
  bool grid = true;
  bool ground_truth = true;
  bool trajectories = true;
  bool particles = true;
  bool scan = true;
  bool keyframes = true;
  bool gt_points = true;
  bool people = true;
  bool voxels = true;        // the map's OctoMap, in the 3-D view
  bool error_map = false;    // the primary run's error heat map (engine/eval/error_map.h)
  bool map_changes = false;  // cells the log's scans contradict (engine/mapping/map_change.h)
};

struct SceneInputs {
  const Workspace* workspace = nullptr;
  const OccupancyGrid* display_grid = nullptr;  // the map (or the masked map) to draw
  std::uint64_t grid_version = 0;
  std::vector<const RunRecord*> runs;  // the first is the primary run (particles, scan, GT errors)
  Timestamp cursor = 0;
  LayerFlags layers;
  Timestamp highlighted_keyframe = -1;   // the keyframe the camera dock shows (outlined)
  int selected_library_keyframe = -1;    // the keyframe browser's (library index; outlined)
  std::vector<int> retrieved_keyframes;  // the browser's query results (library indices; outlined)
  // The analysis layers to draw (AnalysisLayerCache, as the flags asked);
  // null: none.
  const std::vector<RenderScene::CellLayer>* cell_layers = nullptr;
};

// The colour (0xRRGGBB, engine/plot/palette.h) of each of `runs` shown
// together: its pipeline's slot in the workspace's project; of two runs of
// one pipeline the older (lower id) keeps it, the newer takes a free slot.
std::vector<std::uint32_t> ShownRunColors(const Workspace* ws, const std::vector<const RunRecord*>& runs);

// Fills everything but the view (view_2d / fit_view are left as they are).
void ComposeScene(const SceneInputs& in, RenderScene* scene);

}  // namespace locstudio
