#pragma once
// Workspace: what the studio has open — an engine Session (the log, its
// ground truth, the map as opened, the GT points, the people of a simulated
// log, the pipelines and the registry) plus the studio's edits: the
// editable map and its mask, the ground-truth points, the named parameter
// sets and the camera keyframes. Qt-free. Every way of opening goes through
// Session::Open:
//  * a project.yaml (or a folder holding one), as written;
//  * a preset folder without project.yaml or its scenario.yaml: a project
//    that simulates the scenario, with map.yaml beside it (else the
//    simulated world's grid) and every registry pipeline;
//  * a log (anything LoadSensorLog reads) plus a map_server YAML: a project
//    of that log and map with every registry pipeline.
// When no pipeline of the project uses the camera, a simulated RGB-D camera
// is previewed at 1 Hz and 320 x 240 so opening stays interactive; the
// camera has its own random stream, so the LiDAR, odometry and IMU streams
// and every run are those of the batch tool bit for bit.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/io/map_server.h"
#include "engine/project/parameter_sets.h"
#include "engine/project/project_edit.h"
#include "engine/project/session.h"
#include "engine/render/render_scene.h"
#include "maps/hybrid_map.h"
#include "maps/occupancy_grid.h"
#include "widgets/studio/keyframes.h"

namespace locstudio {

struct Workspace {
  std::string name;
  std::string source_path;  // what was opened
  std::string map_path;     // map_server YAML the map is saved to
  std::shared_ptr<const Session> session;
  std::shared_ptr<const SensorLog> log;  // the session's log (shares its ownership)
  OccupancyGrid map;                     // the edited map (starts as the session's)
  MapServerMetadata map_metadata;
  OccupancyGrid mask;                       // same geometry as map; kOccupied = ignore for localization
  std::vector<GroundTruthPoint> gt_points;  // edited (start as the session's)
  std::vector<KeyframeMarker> keyframes;    // the map's keyframe library, else the log's camera frames
  // An .lsmap map as opened: its keyframe library, OctoMap and provenance
  // (the grid, mask and GT points above are the edited copies); null for a
  // map_server map.
  std::shared_ptr<const HybridMap> hybrid_map;
  std::vector<RenderScene::Voxel> octomap_voxels;  // the hybrid map's OctoMap, occupied leaves
  std::string octomap_problem;                     // why octomap_voxels is empty though the map has an OctoMap
  // The studio's own files beside the project (LoadStudioFiles): the named
  // parameter sets and, in the mask, the ignore-for-localization areas.
  std::vector<ParameterSet> parameter_sets;
  // Opened from a project.yaml: the project as last committed to
  // project_file (SaveProject updates it with the parts it names and
  // hashes); null otherwise.
  std::shared_ptr<Project> project;
  std::string project_file;
  // The parts as last saved (or opened): a Save writes only the parts that
  // differ from these (MarkSaved).
  OccupancyGrid saved_map, saved_mask;
  std::vector<GroundTruthPoint> saved_gt_points;
  // Files this workspace's Saves wrote (absolute): a later Save may write
  // them again without asking.
  std::vector<std::string> written_files;

  const Trajectory& ground_truth() const { return session->ground_truth(); }
  const std::vector<PersonTrack>& people() const { return session->people(); }
  // The pipelines the studio runs: the project's (as opened).
  const std::vector<PipelineSpec>& pipelines() const { return session->project().pipelines; }
  Timestamp StartStamp() const { return log && !log->empty() ? log->StartStamp() : 0; }
  Timestamp EndStamp() const { return log && !log->empty() ? log->EndStamp() : 0; }
};

// A project.yaml (or its folder), else a preset folder or its scenario.yaml.
Expected<Workspace> OpenWorkspace(const std::string& path, std::shared_ptr<const LocalizerRegistry> registry,
                                  const ProgressFn& progress = {}, const CancelToken& cancel = {});

// A recorded log and a map_server map.
Expected<Workspace> OpenLogAndMap(const std::string& log_path, const std::string& map_yaml_path,
                                  std::shared_ptr<const LocalizerRegistry> registry, const ProgressFn& progress = {},
                                  const CancelToken& cancel = {});

// What the studio's Save of a project writes. Save never overwrites a file
// silently: each part edited since the last save (map, mask, GT points)
// goes to a file of its own beside the project — map_edited.yaml (+ .pgm),
// mask_edited.yaml (+ .pgm), gt_points.csv, numbered (_2, _3, ...) past
// files that exist already and were not written by this workspace — and
// the project file changes only when the user agrees (update_project):
//  * update_project: a part the project names in a file of an earlier Save
//    (its name starts as above) is saved over it; the project file is
//    edited in place (engine/project/project_edit.h) to name and hash the
//    parts and to hold `pipelines` (params and seeds), in one commit
//    (SaveProjectWithParts);
//  * else: the parts go to files the project does not name, and the
//    project file stays byte for byte.
// When the project's map is an .lsmap (map.file: X.lsmap) and the project
// file is updated, the map goes into that .lsmap (its localization grid
// replaced), and so do the mask and the GT points when they are the
// .lsmap's (the project names no mask file and none is beside it; it
// names no GT points file or sampling): one WriteLsmap, atomic
// (SaveProjectWithParts, ProjectParts::lsmap); no map_edited / mask_edited
// side files then. Keeping the project file sends the edits to side files
// as above (the .lsmap stays as it is).
struct SavePlan {
  bool update_project = false;
  std::string map_yaml, mask_yaml, gt_csv;  // absolute; empty: the part is not written
  std::string lsmap;                        // absolute: the project's .lsmap the edits below go into; empty: none
  bool lsmap_mask = false;                  // the mask is the .lsmap's: it goes there, not to mask_yaml
  bool lsmap_gt = false;                    // the GT points are the .lsmap's: they go there, not to gt_csv
  std::vector<std::string> written;         // the files written, in order (map YAML and PGM, ...)
  std::vector<std::string> replaced;        // of those, the ones that exist now
  std::vector<PipelineSpec> pipelines;      // update_project: the pipelines as saved; empty: as they are
  std::vector<ProjectKeyChange> changes;    // update_project: what the project file changes (hashes as placeholders)
  bool empty() const { return written.empty() && changes.empty(); }
};
// `map_yaml`: where the map goes when it is written (Save Map As); empty:
// as above. `pipelines`: the values to save into the project file (the
// parameter panel's), empty for none.
Expected<SavePlan> PlanSave(const Workspace& ws, bool update_project, const std::vector<PipelineSpec>& pipelines = {},
                            const std::string& map_yaml = "");
// Carries the plan out; afterwards the saved parts are the workspace's
// baseline (MarkSaved), and with update_project ws.project and ws.map_path
// name what was saved. A kill at any instant leaves the project as it was
// or as saved, never a mix (test_studio_workspace_save).
Status SaveProject(Workspace& ws, const SavePlan& plan);
// The parts as they are now become the baseline of the next Save.
void MarkSaved(Workspace* ws);
// Writes pipeline `spec` of the workspace (an amcl pipeline) with its
// parameters as a nav2 amcl params file (engine/io/nav2_params.h).
Status ExportNav2Params(const Workspace& ws, const PipelineSpec& spec, const std::string& path);

// The folder of the studio's own files: the project's folder (for a preset
// or a log + map: the preset's or the map's folder).
std::string StudioDir(const Workspace& ws);
// The project's mask (map.mask, else StudioDir/mask.yaml; map_server:
// occupied = ignore for localization).
std::string MaskPath(const Workspace& ws);
// StudioDir/param_sets.yaml (engine/project/parameter_sets.h).
std::string ParameterSetsPath(const Workspace& ws);
// Reads the mask and the parameter sets saved beside the workspace (missing
// files are no error). A bad file is a message (file:line) in `warnings`
// and is left out: the workspace still opens, with an empty mask or no sets.
void LoadStudioFiles(Workspace* ws, std::vector<std::string>* warnings);
// Writes the mask atomically when any cell is masked, or when a mask file
// exists already (so clearing the mask is saved too). For a workspace
// without a project file; SaveProject saves a project's mask.
Status SaveMask(const Workspace& ws);

}  // namespace locstudio
