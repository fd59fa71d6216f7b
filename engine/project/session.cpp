// Session: opening a project's inputs, and the runs kept by index.

#include "engine/project/session.h"

#include <chrono>
#include <cmath>

#include "engine/core/check.h"

#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/io/map_server.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio {

namespace {

struct Simulated {
  SensorLog log;
  std::vector<PersonTrack> people;
  OccupancyGrid world_grid;
  std::vector<Kidnap> kidnaps;
};

Expected<Simulated> SimulateInput(const Project& project, const ProgressFn& progress, const CancelToken& cancel) {
  LS_ASSIGN_OR_RETURN(const Scenario scenario, LoadProjectScenario(project));
  OccupancyGrid world_map;
  if (!scenario.world.map.empty()) {
    LS_ASSIGN_OR_RETURN(world_map, ReadMapServerMap(scenario.world.map));
  }
  LS_ASSIGN_OR_RETURN(SimulationResult sim,
                      Simulate(scenario, scenario.world.map.empty() ? nullptr : &world_map, progress, &cancel));
  std::vector<Kidnap> kidnaps;
  for (const KidnapEvent& k : sim.kidnaps) kidnaps.push_back({k.stamp, k.T_world_base_before, k.T_world_base_after});
  return Simulated{std::move(sim.log), std::move(sim.people), std::move(sim.world_grid), std::move(kidnaps)};
}

}  // namespace

Expected<Scenario> LoadProjectScenario(const Project& project) {
  const std::string path = project.Resolve(project.input.simulate);
  LS_ASSIGN_OR_RETURN(Scenario scenario, LoadScenarioFile(path));
  std::vector<ConfigView> views = scenario.Views();
  for (const auto& set : project.input.set) {
    Status s = ApplyOverride(set, views);
    if (!s.ok()) return InvalidArgument("input.set '" + set + "': " + s.message());
  }
  if (project.input.seed >= 0) scenario.settings.seed = project.input.seed;
  LS_RETURN_IF_ERROR(scenario.Validate());
  return scenario;
}

std::vector<GroundTruthPoint> SampleGtPoints(const Trajectory& gt, double every_s, bool heading) {
  std::vector<GroundTruthPoint> points;
  if (gt.empty() || !(every_s > 0)) return points;
  const Timestamp step = SecondsToStamp(every_s);
  if (step <= 0) return points;
  int n = 0;
  for (Timestamp t = gt.StartStamp(); t <= gt.EndStamp() && n < 100000; t += step) {
    const auto pose = gt.At(t);
    if (!pose) continue;
    const Pose2 p = pose->ToPose2();
    GroundTruthPoint point;
    point.name = "P" + std::to_string(++n);
    point.stamp = t;
    point.x_m = p.x();
    point.y_m = p.y();
    point.yaw_rad = heading ? p.yaw() : 0.0;
    point.has_yaw = heading;
    points.push_back(point);
  }
  return points;
}

Expected<std::unique_ptr<Session>> Session::Open(Project project, std::shared_ptr<const LocalizerRegistry> registry,
                                                 const SessionOptions& options, const ProgressFn& progress,
                                                 const CancelToken& cancel) {
  LS_CHECK(registry != nullptr) << "Session::Open without a registry";
  LS_RETURN_IF_ERROR(project.Validate(*registry));
  LS_RETURN_IF_ERROR(project.VerifyParts(project.source_file.empty() ? "project" : project.source_file));
  const auto t_open = std::chrono::steady_clock::now();
  std::unique_ptr<Session> s(new Session());
  s->registry_ = std::move(registry);
  s->project_ = std::move(project);
  LS_RETURN_IF_ERROR(s->LoadInput(options, progress, cancel));
  if (cancel.cancelled()) return Cancelled();
  LS_RETURN_IF_ERROR(s->LoadMap(options, progress, cancel));
  if (cancel.cancelled()) return Cancelled();
  LS_RETURN_IF_ERROR(s->LoadGtPoints());
  s->results_.resize(s->project_.pipelines.size());
  s->info_.open_s = SecondsSince(t_open);
  ReportProgress(progress, 1.0, "opened");
  return s;
}

Status Session::LoadInput(const SessionOptions& options, const ProgressFn& progress, const CancelToken& cancel) {
  if (!project_.input.simulate.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    LS_ASSIGN_OR_RETURN(Simulated sim, SimulateInput(project_, ProgressSlice(progress, 0.0, 0.6), cancel));
    log_ = std::make_shared<const SensorLog>(std::move(sim.log));
    people_ = std::move(sim.people);
    kidnaps_ = std::move(sim.kidnaps);
    world_grid_ = std::move(sim.world_grid);
    info_.simulate_s = SecondsSince(t0);
    info_.log_source = "simulated from " + project_.input.simulate;
  } else {
    ReportProgress(progress, 0.0, "reading log");
    const std::string path = project_.Resolve(project_.input.log);
    if (options.stream_log) {
      LS_ASSIGN_OR_RETURN(source_, OpenLogSource(path));
      if (const SensorLog* held = source_->InMemory()) log_ = std::shared_ptr<const SensorLog>(source_, held);
    } else {
      LS_ASSIGN_OR_RETURN(SensorLog log, LoadSensorLog(path));
      log_ = std::make_shared<const SensorLog>(std::move(log));
    }
    info_.log_source = project_.input.log;
  }
  if (!source_) source_ = InMemoryLogSource(log_);
  // One pass for the ground truth and the log's extent and counts.
  LS_ASSIGN_OR_RETURN(auto stream, source_->Open());
  bool first = true;
  while (const SensorEvent* e = stream->Next()) {
    if (first) info_.log_start = StampOf(*e);
    first = false;
    info_.log_end = StampOf(*e);
    ++info_.event_counts[static_cast<std::size_t>(KindOf(*e))];
    if (const auto* g = std::get_if<GroundTruthPose>(e)) ground_truth_.Add(g->stamp, g->T_world_base);
  }
  LS_RETURN_IF_ERROR(stream->status());
  ground_truth_.name = "ground truth";
  return Status::Ok();
}

const SensorLog& Session::log() const {
  LS_CHECK(log_ != nullptr) << "Session::log() on a streamed log (see log_in_memory())";
  return *log_;
}

RunInputs Session::Inputs() const {
  RunInputs in;
  in.log = source_.get();
  in.map = run_map_;
  in.hybrid_map = hybrid_map_;
  in.ground_truth = &ground_truth_;
  in.gt_points = &gt_points_;
  in.evaluation = project_.evaluation;
  in.lost_track = project_.lost_track;
  return in;
}

Expected<std::shared_ptr<const PipelineRun>> Session::Run(const PipelineSpec& spec, const RunOverrides& overrides,
                                                          const ProgressFn& progress, const CancelToken& cancel) const {
  RunInputs inputs = Inputs();
  if (overrides.map) inputs.map = overrides.map;
  if (overrides.gt_points != nullptr) inputs.gt_points = overrides.gt_points;
  inputs.run_options.keep_features = overrides.keep_features;
  LS_ASSIGN_OR_RETURN(PipelineRun run, RunPipelineOnLog(*registry_, spec, inputs, progress, cancel));
  return std::shared_ptr<const PipelineRun>(std::make_shared<PipelineRun>(std::move(run)));
}

Expected<std::shared_ptr<const PipelineRun>> Session::RunPipeline(std::size_t index, const ProgressFn& progress,
                                                                  const CancelToken& cancel) {
  if (index >= project_.pipelines.size()) {
    return InvalidArgument("pipeline index " + std::to_string(index) + " out of range (the project has " +
                           std::to_string(project_.pipelines.size()) + ")");
  }
  LS_ASSIGN_OR_RETURN(auto run, Run(project_.pipelines[index], {}, progress, cancel));
  results_[index] = run;
  return run;
}

Expected<GtPointsResult> Session::EvaluateGtPoints(const Trajectory& estimate,
                                                   const std::vector<GroundTruthPoint>& points) const {
  return ComputeGtPointErrors(points, estimate, project_.evaluation);
}

Expected<std::unique_ptr<Session>> Session::Derive(SessionDerivation d) const {
  std::unique_ptr<Session> s(new Session());
  s->project_ = project_;
  s->project_.pipelines = std::move(d.pipelines);
  LS_RETURN_IF_ERROR(s->project_.Validate(*registry_));
  s->info_ = info_;
  s->registry_ = registry_;
  s->log_ = log_;
  s->source_ = source_;
  s->ground_truth_ = ground_truth_;
  s->world_grid_ = world_grid_;
  s->map_ = d.map ? std::move(d.map) : map_;
  s->run_map_ = d.run_map ? std::move(d.run_map) : (s->map_ == map_ ? run_map_ : s->map_);
  s->mask_ = mask_;
  s->hybrid_map_ = hybrid_map_;
  s->lsmap_ = lsmap_;
  s->gt_points_ = d.gt_points ? std::move(*d.gt_points) : gt_points_;
  s->people_ = people_;
  s->kidnaps_ = kidnaps_;
  if (!d.map_source.empty()) s->info_.map_source = std::move(d.map_source);
  s->results_.resize(s->project_.pipelines.size());
  return s;
}

std::shared_ptr<const PipelineRun> Session::Result(std::size_t index) const {
  return index < results_.size() ? results_[index] : nullptr;
}

void Session::SetResult(std::size_t index, std::shared_ptr<const PipelineRun> run) {
  if (index < results_.size()) results_[index] = std::move(run);
}

}  // namespace locstudio
