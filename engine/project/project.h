#pragma once
// Project: one `project.yaml` that says what to run and how to judge it —
// the input log (a file, or a scenario simulated on the fly), the map (a
// map_server YAML, or built from the log's ground truth), ground-truth
// points, the pipelines to run with their parameters, seeds and initial
// poses, the evaluation settings and the report options.
//
//   schema_version: 1
//   name: dynamic-corridor
//   input:
//     simulate: scenario.yaml          # or  log: ../data/intel.log.gz
//                                       # (${NAME:-default} expands: engine/core/file_util.h)
//     seed: 11                          # simulate only; -1 = the scenario's seed
//     set: [scenario.duration=60]       # simulate only; scenario overrides
//   map:
//     build: ground_truth               # or  file: map.yaml | map.lsmap, or  build: slam
//     # mask: mask.yaml                 # the mask (default: mask.yaml beside the project, if any)
//     # keyframes: tour                 # a keyframe library from a mapping tour (simulate only)
//     # file_sha256: <hex>, mask_sha256: <hex>   # the parts' hashes, written by the studio's Save
//                                       # (engine/project/project_save.h) and checked by Load
//   mapping: {resolution: 0.05}         # GridMapperConfig (build: ground_truth or slam)
//   slam: {loop.min_score: 0.6}         # SlamConfig (build: slam)
//   keyframes: {min_distance: 0.5}      # KeyframeBuilderConfig (map.keyframes: tour)
//   ground_truth_points:
//     every: 10                         # sampled from the ground truth every 10 s
//     # file: gt_points.csv             # or a ground-truth points CSV (file_sha256: its hash)
//   evaluate: {align: none}             # EvaluationConfig
//   lost_track: {min_duration_s: 2}     # LostTrackConfig (engine/pipeline/lost_track.h)
//   report: {title: Dynamic corridor, embed_images: true}
//   pipelines:
//     - name: amcl
//       pipeline: amcl                  # mcl | amcl | emcl2 | lidar_odom
//       seed: 1
//       init: gt                        # gt | global | x,y,yaw (or [x, y, yaw])
//       params:
//         amcl: {max_particles: 2000}
//
// The flat sections (input, map, mapping, slam, keyframes,
// ground_truth_points, evaluate, lost_track, report) go through config field tables; pipelines have their own strict
// reader, and every parameter is checked against its pipeline's field table
// when the file is read. Unknown keys are errors naming file:line. Paths are
// relative to the project file.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"
#include "engine/eval/error_map.h"
#include "engine/eval/evaluation.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/mapping/map_change.h"
#include "engine/mapping/slam/slam_config.h"
#include "engine/pipeline/lost_track.h"
#include "engine/pipeline/registry.h"
#include "engine/vision/keyframe_builder.h"

namespace locstudio {

// "input" section (flat part): exactly one of log / simulate.
struct ProjectInput {
  std::string log;               // any log LoadSensorLog reads (CARMEN, TUM RGB-D folder, native dataset)
  std::string simulate;          // a scenario YAML simulated when the session opens
  int seed = -1;                 // simulate: overrides the scenario's seed when >= 0
  std::vector<std::string> set;  // simulate: "section.key=value" scenario overrides (list, own reader)

  static const FieldTable<ProjectInput>& Fields();
  Status Validate() const;
};

// "map" section: exactly one of file / build.
struct ProjectMap {
  std::string file;         // map_server YAML, or an .lsmap hybrid map (Session: precedence of its annotations)
  std::string file_sha256;  // optional: SHA-256 of `file` as saved with this project (see Save below)
  std::string mask;         // ignore-for-localization mask YAML; empty: mask.yaml beside the project, if any
  std::string mask_sha256;  // optional: SHA-256 of `mask` as saved with this project
  std::string build;        // "ground_truth": BuildGridMap over the log's ground truth with `mapping`;
                            // "slam": BuildGridMap over SLAM's poses (engine/project/slam_trajectory.h);
                            // "world": the simulator's world grid (simulated input only)
  // "tour": a keyframe library (hybrid_map().keyframes) from a mapping tour,
  // the project's scenario simulated once more with the camera on, without
  // its kidnaps and people, in the same world (world.texture_seed), built
  // with the `keyframes` section over the tour's ground truth (simulated
  // input only; replaces an .lsmap's own keyframes). "": none.
  std::string keyframes;
  int tour_seed = -1;                // the tour's scenario seed; -1: the run's scenario seed + 1000
  double tour_camera_rate_hz = 5.0;  // the tour's camera rate

  static const FieldTable<ProjectMap>& Fields();
  Status Validate() const;
};

// "ground_truth_points" section: a CSV, or points sampled from the ground
// truth (named P1, P2, ...), or none.
struct ProjectGtPoints {
  std::string file;         // ground-truth points CSV (engine/io/gt_points_io.h)
  std::string file_sha256;  // optional: SHA-256 of `file` as saved with this project
  double every_s = 0.0;     // > 0: one point every this many seconds of ground truth, from its start
  bool heading = true;      // sampled points carry the ground-truth heading

  static const FieldTable<ProjectGtPoints>& Fields();
  Status Validate() const;
};

// "report" section.
struct ReportOptions {
  std::string title;         // empty: the project name
  bool embed_images = true;  // images also inlined as base64 in index.html
  int map_width_px = 1400;
  int map_height_px = 900;
  int plot_width_px = 660;  // two plots side by side on a 1440 px wide page
  int plot_height_px = 340;
  bool layers = true;          // error_map.png (best run) and map_change.png (the log against the map)
  ErrorMapConfig error_map;    // report.error_map.*: the heat map's bins
  MapChangeConfig map_change;  // report.map_change.*: what counts as a change

  static const FieldTable<ReportOptions>& Fields();
  Status Validate() const;
};

// One parameter of a pipeline: section.key = value, with the line it came
// from (0 when set in code) for error messages.
struct ParamSetting {
  std::string section;
  std::string key;
  std::string value;
  long line = 0;
};

struct PipelineSpec {
  std::string name;                  // unique within the project; names the outputs
  std::string pipeline;              // registry name: mcl, amcl, emcl2, lidar_odom
  std::vector<ParamSetting> params;  // applied in order over the pipeline's defaults
  std::uint64_t seed = 1;
  std::string init = "gt";  // gt | global | x,y,yaw (metres, radians)
  long line = 0;            // line of the entry in the file it was read from (0 when made in code)

  // Sets (or replaces) one parameter; for live tuning.
  void Set(const std::string& section, const std::string& key, const std::string& value);
};

// Where Parse found the parts of a project (1-based lines, 0 for parts
// made in code or absent): Validate(file) reports its findings there.
struct ProjectLines {
  long name = 0;
  long input = 0;
  long map = 0;
  long mapping = 0;
  long slam = 0;
  long keyframes = 0;
  long gt_points = 0;
  long evaluate = 0;
  long lost_track = 0;
  long report = 0;
  long pipelines = 0;
  long map_file_sha256 = 0;  // the hash keys (VerifyParts reports there)
  long map_mask_sha256 = 0;
  long gt_file_sha256 = 0;
};

struct Project {
  static constexpr int kSchemaVersion = 1;

  std::string name = "project";
  ProjectInput input;
  ProjectMap map;
  GridMapperConfig mapping;
  SlamConfig slam;                  // map.build: slam
  KeyframeBuilderConfig keyframes;  // map.keyframes: tour
  ProjectGtPoints gt_points;
  EvaluationConfig evaluation = DefaultEvaluation();
  LostTrackConfig lost_track;
  ReportOptions report;
  std::vector<PipelineSpec> pipelines;

  // The folder relative paths are resolved against (the project file's
  // folder after Load; empty = the working directory).
  std::string base_dir;
  std::string source_file;  // the file Parse read (names it in VerifyParts' messages); empty when made in code
  ProjectLines lines;

  // Strict reader; `file` names the source in messages and sets base_dir.
  // Pipelines and their parameters are checked against `registry`.
  static Expected<Project> Parse(std::string_view yaml_text, const std::string& file,
                                 const LocalizerRegistry& registry);
  // Parse, then VerifyParts.
  static Expected<Project> Load(const std::string& path, const LocalizerRegistry& registry);
  // YAML that Parse reads back to an equal project.
  std::string ToYaml() const;
  // Writes atomically. Relative paths are rewritten relative to the new
  // file's folder when it differs from base_dir.
  Status Save(const std::string& path) const;

  // Cross-section checks (names unique, known pipelines, parameters valid).
  // Pipelines and parameters are checked against `registry`. With `file`,
  // each failure is a parse error at `file`:line of the entry at fault (a
  // pipeline's entry, a section's key, a parameter's line).
  Status Validate(const LocalizerRegistry& registry, const std::string& file = "") const;
  // The parts a project file saved with hashes (map.file_sha256,
  // map.mask_sha256, ground_truth_points.file_sha256) are the files it was
  // saved with: a part missing or with another hash is a mixed project (the
  // project file of one save beside a part of another), refused with a parse
  // error at `file`:line of the hash. Parts without a hash are not checked,
  // so projects written before the hashes (or by hand) load as before.
  Status VerifyParts(const std::string& file) const;
  // The mask YAML the project uses, resolved: map.mask, else mask.yaml
  // (kMaskFile) beside the project file.
  std::string MaskPath() const;
  // `path` resolved against base_dir (absolute paths unchanged; empty stays
  // empty), after ${NAME} and ${NAME:-default} are expanded (ExpandEnvPath).
  std::string Resolve(const std::string& path) const;
  // Index of the pipeline named `name`, or -1.
  int FindPipeline(const std::string& name) const;

  // Localization is judged in the map frame: no alignment.
  static EvaluationConfig DefaultEvaluation();
};

}  // namespace locstudio
