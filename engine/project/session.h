#pragma once
// Session: a Project materialized — the log loaded (or simulated), the map
// loaded (or built from the ground truth, or the simulated world's grid),
// the mask beside the project applied, the ground-truth points read (or
// sampled) — and the one place where a pipeline is run on a log and
// evaluated. The studio, `locstudio-batch localize`, `report` and studies
// all run through Session::Run, so the same project, parameters and seed
// give the same trajectory bit for bit everywhere.
//
//   auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
//   LS_ASSIGN_OR_RETURN(Project project, Project::Load(path, *registry));
//   LS_ASSIGN_OR_RETURN(auto session, Session::Open(std::move(project), registry));
//   // (Open, like Load, refuses a mixed project: Project::VerifyParts)
//   LS_ASSIGN_OR_RETURN(auto run, session->RunPipeline(0));
//   // live tuning: the project's spec with other values, on an edited map
//   PipelineSpec tuned = session->project().pipelines[0];
//   tuned.Set("amcl", "max_particles", "500");
//   LS_ASSIGN_OR_RETURN(auto trial, session->Run(tuned, {.map = edited_and_masked}));
//
// A map file named .lsmap is a hybrid map (maps/hybrid_map.h): its
// localization grid is map(); hybrid_map() gives the rest (keyframes,
// OctoMap, other grids). Its annotations fill in what the project does not
// say itself (precedence, highest first):
//   mask:      map.mask, else mask.yaml beside the project when it exists,
//              else the .lsmap's annotation mask, else none;
//   GT points: ground_truth_points.file or .every, else the .lsmap's
//              annotation points, else none.
// SessionInfo::mask_from_map / gt_points_from_map say when the .lsmap's
// were used (the studio's Save writes edits of those back into it).
//
// No globals: the registry is shared by everything the session makes.
// Threads: Open and RunPipeline mutate; Run and the accessors only read, so
// several Run calls may proceed at once on different threads while no
// RunPipeline / SetResult is in progress.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/eval/kidnap_eval.h"
#include "engine/pipeline/registry.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sim/people.h"
#include "engine/sim/scenario.h"
#include "maps/hybrid_map.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct SessionOptions {
  // Read the project's mask (Project::MaskPath(): map.mask, else mask.yaml
  // beside the project) and run
  // every pipeline on the masked map; a malformed or mismatched mask is an
  // error. The studio reads the mask itself (a bad one is a warning there)
  // and passes the masked map of its edits with each run.
  bool read_mask = true;
  // Stream a recorded log from its files on every run instead of holding
  // it (engine/io's OpenLogSource: native datasets stream, other formats
  // are held anyway), so memory does not grow with the log; the batch
  // commands set it. log() is then unavailable (log_source() is).
  bool stream_log = false;
};

struct SessionInfo {
  std::string log_source;  // the log path, or "simulated from <scenario>"
  std::string map_source;  // the map path, "built from ground truth", "built by SLAM" or "simulated world"
  // Where hybrid_map()'s keyframes came from: the .lsmap's path, or
  // "mapping tour (seed N, K keyframes)" (map.keyframes: tour); empty
  // without keyframes.
  std::string keyframe_source;
  std::string mask_source;          // the mask file applied (or found), or empty
  bool mask_from_map = false;       // the mask is the .lsmap's annotation mask
  bool gt_points_from_map = false;  // the GT points are the .lsmap's annotation points
  std::size_t masked_cells = 0;
  Timestamp log_start = 0;  // the log's first and last stamps (0 for an empty log)
  Timestamp log_end = 0;
  std::array<std::size_t, kSensorKindCount> event_counts{};  // by SensorKind
  double log_duration_s() const { return StampToSeconds(log_end - log_start); }
  std::size_t count(SensorKind kind) const { return event_counts[static_cast<std::size_t>(kind)]; }
  double open_s = 0.0;  // wall time of Open (loading/simulating + mapping)
  double simulate_s = 0.0;
  double mapping_s = 0.0;
  double tour_s = 0.0;  // the mapping tour: simulating it and building its keyframe library
};

// What a run may take from the caller instead of the session.
struct RunOverrides {
  // The map the pipeline localizes on (e.g. the studio's edited map with its
  // mask applied); null: the session's run_map().
  std::shared_ptr<const OccupancyGrid> map;
  // Ground-truth points to evaluate at; null: the session's.
  const std::vector<GroundTruthPoint>* gt_points = nullptr;
  // Keep each step's FrameFeatures (RunOptions::keep_features): the
  // studio's camera overlay.
  bool keep_features = false;
};

// What a derived session (Session::Derive) takes instead of its base's:
// the studio's report of its current runs names them, the edited map and
// the edited GT points here.
struct SessionDerivation {
  std::vector<PipelineSpec> pipelines;                     // replace the project's (each name unique)
  std::shared_ptr<const OccupancyGrid> map;                // the map as edited; null: the base's
  std::shared_ptr<const OccupancyGrid> run_map;            // the map the runs used (mask applied); null: `map`
  std::optional<std::vector<GroundTruthPoint>> gt_points;  // nullopt: the base's
  std::string map_source;                                  // info().map_source; empty: the base's
};

class Session {
 public:
  static Expected<std::unique_ptr<Session>> Open(Project project, std::shared_ptr<const LocalizerRegistry> registry,
                                                 const SessionOptions& options = {}, const ProgressFn& progress = {},
                                                 const CancelToken& cancel = {});

  const Project& project() const { return project_; }
  const SessionInfo& info() const { return info_; }
  // The log held in memory (not with SessionOptions::stream_log on a
  // streamable log: log_in_memory() says).
  const SensorLog& log() const;
  bool log_in_memory() const { return log_ != nullptr; }
  std::shared_ptr<const LogSource> log_source() const { return source_; }
  const Trajectory& ground_truth() const { return ground_truth_; }
  // The map as loaded or built (null when the project has none).
  std::shared_ptr<const OccupancyGrid> map() const { return map_; }
  // The hybrid map when map.file is an .lsmap (map() is its localization
  // grid), or map() with the keyframe library of a mapping tour
  // (map.keyframes: tour, which replaces an .lsmap's own keyframes); null
  // otherwise (map_server maps and built maps without a tour).
  std::shared_ptr<const HybridMap> hybrid_map() const { return hybrid_map_; }
  // The .lsmap of map.file as read (its own keyframes, whatever a tour
  // replaced them with in hybrid_map()): what a Save into the file starts
  // from. Null when map.file is not an .lsmap.
  std::shared_ptr<const HybridMap> lsmap() const { return lsmap_; }
  // The map the runs use: map() with the mask applied (map() without one).
  std::shared_ptr<const OccupancyGrid> run_map() const { return run_map_; }
  // The mask read beside the project (with SessionOptions::read_mask), or
  // the .lsmap's annotation mask (kept even without read_mask, applied to
  // run_map() only with it), or null.
  std::shared_ptr<const OccupancyGrid> mask() const { return mask_; }
  const std::vector<GroundTruthPoint>& gt_points() const { return gt_points_; }
  // Simulated people (empty for recorded logs), for the people layer.
  const std::vector<PersonTrack>& people() const { return people_; }
  // The simulated kidnaps (empty for recorded logs), for the kidnap evaluation.
  const std::vector<Kidnap>& kidnaps() const { return kidnaps_; }
  const LocalizerRegistry& registry() const { return *registry_; }
  std::shared_ptr<const LocalizerRegistry> shared_registry() const { return registry_; }

  // The inputs every run of this session shares.
  RunInputs Inputs() const;

  // Runs any spec on the session's inputs (the project's pipelines, or one
  // with other parameters, seed or initial pose), with the caller's map and
  // GT points where given; keeps nothing.
  Expected<std::shared_ptr<const PipelineRun>> Run(const PipelineSpec& spec, const RunOverrides& overrides = {},
                                                   const ProgressFn& progress = {},
                                                   const CancelToken& cancel = {}) const;
  // Runs project().pipelines[index] and keeps the result (replacing an older one).
  Expected<std::shared_ptr<const PipelineRun>> RunPipeline(std::size_t index, const ProgressFn& progress = {},
                                                           const CancelToken& cancel = {});

  // The errors of `estimate` at `points`, judged as the session's runs are
  // (the project's evaluation settings); for points edited after a run.
  Expected<GtPointsResult> EvaluateGtPoints(const Trajectory& estimate,
                                            const std::vector<GroundTruthPoint>& points) const;

  // A session on the same log, ground truth and people with `d`'s
  // pipelines, map and points, and no kept results; cheap (the log is
  // shared, not copied). Validates the pipelines against the registry.
  Expected<std::unique_ptr<Session>> Derive(SessionDerivation d) const;

  // The kept result of pipeline `index`, or null.
  std::shared_ptr<const PipelineRun> Result(std::size_t index) const;
  // Stores a result obtained elsewhere (e.g. reused from a report folder).
  void SetResult(std::size_t index, std::shared_ptr<const PipelineRun> run);

 private:
  Session() = default;
  Status LoadInput(const SessionOptions& options, const ProgressFn& progress, const CancelToken& cancel);
  Status LoadMap(const SessionOptions& options, const ProgressFn& progress, const CancelToken& cancel);
  Status LoadGtPoints();
  Status ReadMapFile(const ProgressFn& progress);       // session_map.cpp
  Status BuildMapFromSlam(const ProgressFn& progress);  // session_map.cpp: map.build: slam
  Status BuildMapFromGroundTruth(const ProgressFn& progress);
  Status ApplyMask(const SessionOptions& options);
  // map.keyframes: tour (session_tour.cpp): hybrid_map_ = map_ with the
  // keyframe library of a mapping tour.
  Status BuildTourKeyframes(const ProgressFn& progress, const CancelToken& cancel);

  Project project_;
  SessionInfo info_;
  std::shared_ptr<const LocalizerRegistry> registry_;
  std::shared_ptr<const SensorLog> log_;  // null when streamed
  std::shared_ptr<const LogSource> source_;
  Trajectory ground_truth_;
  OccupancyGrid world_grid_;  // simulated input: the simulator's world grid
  std::shared_ptr<const OccupancyGrid> map_, run_map_, mask_;
  std::shared_ptr<const HybridMap> hybrid_map_;
  std::shared_ptr<const HybridMap> lsmap_;  // map.file's .lsmap as read
  std::vector<GroundTruthPoint> gt_points_;
  std::vector<PersonTrack> people_;
  std::vector<Kidnap> kidnaps_;
  std::vector<std::shared_ptr<const PipelineRun>> results_;
};

// The scenario of a project with input.simulate: the file read, input.set
// applied, input.seed when >= 0, validated. Errors name the override.
Expected<Scenario> LoadProjectScenario(const Project& project);

// Points every `every_s` seconds of `gt` from its first pose, named P1, P2, ...
std::vector<GroundTruthPoint> SampleGtPoints(const Trajectory& gt, double every_s, bool heading);

}  // namespace locstudio
