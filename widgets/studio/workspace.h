#pragma once
// Workspace: what the studio has open — the sensor log (read-only, shared
// with run workers), its ground truth, the editable map and its mask, the
// ground-truth points and, for simulated projects, the people tracks.
// Qt-free. A workspace is opened from
//  * a project.yaml (or a folder holding one) through engine/project's
//    Session: the log loaded or simulated, the map loaded or built, the GT
//    points read or sampled. A simulated RGB-D camera is decimated to 1 Hz
//    at 320 x 240 so opening stays interactive (the LiDAR, odometry and IMU
//    streams are unchanged: the camera has its own random stream);
//  * a preset folder without project.yaml or a scenario.yaml (simulated; the
//    map is map.yaml beside it, else the simulator's world grid), or
//  * a log (anything LoadSensorLog reads) plus a map_server YAML.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/io/map_server.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sim/people.h"
#include "maps/occupancy_grid.h"
#include "widgets/studio/keyframes.h"
#include "widgets/studio/parameter_sets.h"

namespace locstudio {

struct Project;
class Session;

struct Workspace {
  std::string name;
  std::string source_path;  // what was opened
  std::string map_path;     // map_server YAML the map is saved to
  std::shared_ptr<const SensorLog> log;
  Trajectory ground_truth;
  OccupancyGrid map;
  MapServerMetadata map_metadata;
  OccupancyGrid mask;  // same geometry as map; kOccupied = ignore for localization
  std::vector<GroundTruthPoint> gt_points;
  std::vector<PersonTrack> people;  // simulated projects only; t = 0 at the log start
  std::vector<KeyframeMarker> keyframes;  // logs with a camera
  // The studio's own files beside the project (LoadStudioFiles): the named
  // parameter sets and, in the mask, the ignore-for-localization areas.
  std::vector<ParameterSet> parameter_sets;
  // Opened from a project.yaml: the project as written (saving updates its
  // map and GT-point files) and the session that owns the log.
  std::shared_ptr<Project> project;
  std::string project_file;
  std::shared_ptr<const Session> session;

  Timestamp StartStamp() const { return log && !log->empty() ? log->StartStamp() : 0; }
  Timestamp EndStamp() const { return log && !log->empty() ? log->EndStamp() : 0; }
};

// A project.yaml (or its folder), else a preset folder or its scenario.yaml.
Expected<Workspace> OpenWorkspace(const std::string& path, const ProgressFn& progress = {},
                                  const CancelToken& cancel = {});

// A recorded log and a map_server map.
Expected<Workspace> OpenLogAndMap(const std::string& log_path, const std::string& map_yaml_path);

// Saves the project file of a workspace opened from one, pointing it at the
// map and GT-point files just written (map_yaml, gt_csv; empty = unchanged).
Status SaveProjectFile(Workspace& ws, const std::string& map_yaml, const std::string& gt_csv);

// The folder of the studio's own files: the project file's folder, else the map's.
std::string StudioDir(const Workspace& ws);
// StudioDir/mask.yaml (map_server: occupied = ignore for localization).
std::string MaskPath(const Workspace& ws);
// StudioDir/param_sets.yaml (parameter_sets.h).
std::string ParameterSetsPath(const Workspace& ws);
// Reads the mask and the parameter sets saved beside the workspace (missing
// files are no error). A bad file is a message (file:line) in `warnings`
// and is left out: the workspace still opens, with an empty mask or no sets.
void LoadStudioFiles(Workspace* ws, std::vector<std::string>* warnings);
// Writes the mask atomically when any cell is masked, or when a mask file
// exists already (so clearing the mask is saved too).
Status SaveMask(const Workspace& ws);

// The map a localizer sees: cells under the mask become unknown.
OccupancyGrid MaskedMap(const OccupancyGrid& map, const OccupancyGrid& mask);

}  // namespace locstudio
