#pragma once
// Session: a Project materialized — the log loaded (or simulated), the map
// loaded (or built from the ground truth), the ground-truth points read (or
// sampled), and the pipeline runs kept by index. No globals: the studio
// owns one per open project and uses it from a worker thread.
//
//   LS_ASSIGN_OR_RETURN(auto session, Session::Open(std::move(project), progress, cancel));
//   LS_ASSIGN_OR_RETURN(auto run, session->RunPipeline(0, progress, cancel));
//   // live tuning: the same inputs, other parameters, nothing stored
//   PipelineSpec tuned = session->project().pipelines[0];
//   tuned.Set("amcl", "max_particles", "500");
//   LS_ASSIGN_OR_RETURN(auto trial, session->Run(tuned, progress, cancel));
//
// Threads: Open and RunPipeline mutate; Run and the accessors only read, so
// several Run calls may proceed at once on different threads while no
// RunPipeline / SetResult is in progress.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/trajectory.h"
#include "engine/pipeline/registry.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project.h"
#include "engine/sensors/sensor_log.h"
#include "engine/sim/people.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct SessionInfo {
  std::string log_source;  // the log path, or "simulated from <scenario>"
  std::string map_source;  // the map path, or "built from ground truth"
  double open_s = 0.0;     // wall time of Open (loading/simulating + mapping)
  double simulate_s = 0.0;
  double mapping_s = 0.0;
};

class Session {
 public:
  static Expected<std::unique_ptr<Session>> Open(Project project, const ProgressFn& progress = {},
                                                 const CancelToken& cancel = {});

  const Project& project() const { return project_; }
  const SessionInfo& info() const { return info_; }
  const SensorLog& log() const { return log_; }
  const Trajectory& ground_truth() const { return ground_truth_; }
  std::shared_ptr<const OccupancyGrid> map() const { return map_; }
  const std::vector<GroundTruthPoint>& gt_points() const { return gt_points_; }
  // Simulated people (empty for recorded logs), for the people layer.
  const std::vector<PersonTrack>& people() const { return people_; }
  const LocalizerRegistry& registry() const { return registry_; }

  // The inputs every run of this session shares.
  RunInputs Inputs() const;

  // Runs project().pipelines[index] and keeps the result (replacing an older one).
  Expected<std::shared_ptr<const PipelineRun>> RunPipeline(std::size_t index, const ProgressFn& progress = {},
                                                           const CancelToken& cancel = {});
  // Runs any spec on the session's inputs (e.g. modified parameters); keeps nothing.
  Expected<std::shared_ptr<const PipelineRun>> Run(const PipelineSpec& spec, const ProgressFn& progress = {},
                                                   const CancelToken& cancel = {}) const;

  // The kept result of pipeline `index`, or null.
  std::shared_ptr<const PipelineRun> Result(std::size_t index) const;
  // Stores a result obtained elsewhere (e.g. reused from a report folder).
  void SetResult(std::size_t index, std::shared_ptr<const PipelineRun> run);

 private:
  Session() = default;
  Project project_;
  SessionInfo info_;
  LocalizerRegistry registry_;
  SensorLog log_;
  Trajectory ground_truth_;
  std::shared_ptr<const OccupancyGrid> map_;
  std::vector<GroundTruthPoint> gt_points_;
  std::vector<PersonTrack> people_;
  std::vector<std::shared_ptr<const PipelineRun>> results_;
};

// Points every `every_s` seconds of `gt` from its first pose, named P1, P2, ...
std::vector<GroundTruthPoint> SampleGtPoints(const Trajectory& gt, double every_s, bool heading);

}  // namespace locstudio
