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
#include "engine/project/session.h"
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
  std::vector<KeyframeMarker> keyframes;    // logs with a camera
  // The studio's own files beside the project (LoadStudioFiles): the named
  // parameter sets and, in the mask, the ignore-for-localization areas.
  std::vector<ParameterSet> parameter_sets;
  // Opened from a project.yaml: the project as last committed to
  // project_file (SaveProject updates it with the parts it names and
  // hashes); null otherwise.
  std::shared_ptr<Project> project;
  std::string project_file;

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

// Saves a workspace opened from a project file as one commit
// (SaveProjectWithParts, engine/project/project_save.h): the map to
// `map_yaml`, the mask (MaskPath; when any cell is masked or the file
// exists), the GT points to `gt_csv` (empty: not written) and last the
// project file naming and hashing them. Afterwards ws.project and
// ws.map_path name what was saved. A kill at any instant leaves the project
// as it was or as saved, never a mix.
Status SaveProject(Workspace& ws, const std::string& map_yaml, const std::string& gt_csv);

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
