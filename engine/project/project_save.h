#pragma once
// Saving a project with its parts (the map YAML + PGM, the mask YAML + PGM,
// the ground-truth points CSV) as one commit: whenever the writer is killed,
// the project file opens as the previous save, complete, or the new one,
// complete; a project file beside parts of another save is refused.
//
// The choice: the project file is the commit point and names and hashes its
// parts (map.file + map.file_sha256, map.mask + map.mask_sha256,
// ground_truth_points.file + file_sha256), as a map YAML names and hashes
// its image (engine/io/map_publish.h); each map YAML hashes its PGM in turn.
// The project folder is the user's (their own files, a project file of any
// name), so the folder is not swapped (PublishedOutput) and only the files
// the project names are written:
//  - When the project file, as last committed, names none of the parts'
//    final paths (a first save, a Save Map As under a new name, or a save
//    killed after its first commit): write the parts at their final paths,
//    then the project file naming them (one rename commits).
//  - Else: write the parts under staged names beside them (<stem>.saving.yaml
//    and .pgm, <stem>.saving.csv), then the project file naming those (the
//    new version is committed), then the parts at their final paths, then
//    the project file naming those, then remove the staged files. A kill
//    anywhere leaves a project file naming a complete set of parts; the
//    steady state is the plain names users expect.
// An .lsmap map (map.file: X.lsmap) is one file that holds the map and its
// annotations: the edits that belong to it (ProjectParts::lsmap) are
// written into it by one WriteLsmap (maps/lsmap_file.h: one SQLite
// transaction in a temporary, renamed over the file), never to side files,
// so a killed save leaves the old map or the new one, whole. When the
// project file hashes the .lsmap (map.file_sha256), the hash is first
// removed from the project file (a commit naming the old map unhashed),
// then the map is written, then the last commit hashes the new map: a kill
// anywhere leaves a project that opens.
// Every file is written by WriteFileAtomic (one rename each). The project
// file is the user's too: an existing one is edited in place, only in the
// keys Save owns (the parts' names and hashes, map.build,
// ground_truth_points.every, the pipelines' params and seeds; engine/project/
// project_edit.h), its comments and other lines kept byte for byte; a new
// one is written by Project::Save. Project::Load and
// Session::Open check the hashes (Project::VerifyParts); projects saved
// without them load as before.

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/io/map_server.h"
#include "engine/project/project.h"
#include "engine/sensors/sensor_types.h"
#include "maps/hybrid_map.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// The edits that go into the project's .lsmap map (see the header comment).
struct LsmapEdits {
  std::string path;                     // the .lsmap the project names in map.file; empty: none
  const HybridMap* base = nullptr;      // the map as opened: keyframes, OctoMap, other grids, provenance are kept
  const OccupancyGrid* grid = nullptr;  // replaces the localization grid; null: kept
  // Replaces the annotation mask (a mask with no cell masked removes it); null: kept.
  const OccupancyGrid* mask = nullptr;
  const std::vector<GroundTruthPoint>* gt_points = nullptr;  // replaces the annotation points; null: kept
};

// What a save writes besides the project file; a part with an empty path
// (or no data) is not written and the project keeps what it names for it.
struct ProjectParts {
  std::string map_yaml;  // where the map goes
  const OccupancyGrid* map = nullptr;
  MapServerMetadata map_metadata;  // its image is named after map_yaml's stem
  std::string mask_yaml;
  const OccupancyGrid* mask = nullptr;
  std::string gt_csv;
  const std::vector<GroundTruthPoint>* gt_points = nullptr;
  LsmapEdits lsmap;  // needs update_project_file (the project names the .lsmap)
  // false: only the parts are written, at paths the project file does not
  // name (a path it names is refused), and the project file stays as it is
  // byte for byte (the user declined to change it).
  bool update_project_file = true;
};

// Saves `*project` to `project_file` with `parts` as one commit (see the
// header comment). `*project` is the project as last committed to
// `project_file` (its names tell which files the current version uses); on
// success it names the parts relative to the project file's folder, with
// their hashes, and base_dir is that folder; the project file is made to
// read as `*project` in the keys Save owns (so pipelines' params changed in
// `*project` are saved too). On an error it names what the last commit
// made. With update_project_file false, `*project` and its file stay.
Status SaveProjectWithParts(Project* project, const std::string& project_file, const ProjectParts& parts);

// The final path of a part a project file names: `path` itself, or, for a
// staged name (<stem>.saving<ext>, what a save killed between its two
// commits leaves named), the path it was staged for.
std::string FinalPartPath(const std::string& path);

}  // namespace locstudio
