// Session: opening a project's inputs, and the runs kept by index.

#include "engine/project/session.h"

#include <chrono>
#include <cmath>

#include "engine/core/config_io.h"
#include "engine/io/format.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/map_server.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/default_registry.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Progress of a sub-step mapped into [lo, hi] of the caller's bar.
ProgressFn Slice(const ProgressFn& progress, double lo, double hi) {
  if (!progress) return {};
  return [progress, lo, hi](double f, std::string_view stage) { progress(lo + (hi - lo) * f, stage); };
}

struct Simulated {
  SensorLog log;
  std::vector<PersonTrack> people;
};

Expected<Simulated> SimulateInput(const Project& project, const ProgressFn& progress, const CancelToken& cancel) {
  const std::string path = project.Resolve(project.input.simulate);
  LS_ASSIGN_OR_RETURN(Scenario scenario, LoadScenarioFile(path));
  std::vector<ConfigView> views = scenario.Views();
  for (const auto& set : project.input.set) {
    Status s = ApplyOverride(set, views);
    if (!s.ok()) return InvalidArgument("input.set '" + set + "': " + s.message());
  }
  if (project.input.seed >= 0) scenario.settings.seed = project.input.seed;
  LS_RETURN_IF_ERROR(scenario.Validate());
  OccupancyGrid world_map;
  if (!scenario.world.map.empty()) {
    LS_ASSIGN_OR_RETURN(world_map, ReadMapServerMap(scenario.world.map));
  }
  LS_ASSIGN_OR_RETURN(SimulationResult sim,
                      Simulate(scenario, scenario.world.map.empty() ? nullptr : &world_map, progress, &cancel));
  return Simulated{std::move(sim.log), std::move(sim.people)};
}

}  // namespace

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

Expected<std::unique_ptr<Session>> Session::Open(Project project, const ProgressFn& progress,
                                                 const CancelToken& cancel) {
  LS_RETURN_IF_ERROR(project.Validate());
  const auto t_open = std::chrono::steady_clock::now();
  std::unique_ptr<Session> s(new Session());
  s->registry_ = MakeDefaultRegistry();

  if (!project.input.simulate.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    LS_ASSIGN_OR_RETURN(Simulated sim, SimulateInput(project, Slice(progress, 0.0, 0.6), cancel));
    s->log_ = std::move(sim.log);
    s->people_ = std::move(sim.people);
    s->info_.simulate_s = SecondsSince(t0);
    s->info_.log_source = "simulated from " + project.input.simulate;
  } else {
    ReportProgress(progress, 0.0, "reading log");
    LS_ASSIGN_OR_RETURN(s->log_, LoadSensorLog(project.Resolve(project.input.log)));
    s->info_.log_source = project.input.log;
  }
  if (cancel.cancelled()) return Cancelled();
  s->ground_truth_ = GroundTruthTrajectory(s->log_);
  s->ground_truth_.name = "ground truth";

  if (!project.map.file.empty()) {
    ReportProgress(progress, 0.6, "reading map");
    LS_ASSIGN_OR_RETURN(OccupancyGrid grid, ReadMapServerMap(project.Resolve(project.map.file)));
    s->map_ = std::make_shared<const OccupancyGrid>(std::move(grid));
    s->info_.map_source = project.map.file;
  } else if (project.map.build == "ground_truth") {
    if (s->ground_truth_.empty()) {
      return InvalidArgument("map.build: ground_truth: the log (" + s->info_.log_source + ") has no ground truth");
    }
    const auto t0 = std::chrono::steady_clock::now();
    LS_ASSIGN_OR_RETURN(GridMapResult built,
                        BuildGridMap(s->log_, s->ground_truth_, project.mapping, Slice(progress, 0.6, 0.95)));
    s->map_ = std::make_shared<const OccupancyGrid>(std::move(built.grid));
    s->info_.mapping_s = SecondsSince(t0);
    s->info_.map_source = "built from ground truth";
  }
  if (cancel.cancelled()) return Cancelled();

  if (!project.gt_points.file.empty()) {
    LS_ASSIGN_OR_RETURN(s->gt_points_, ReadGtPointsCsv(project.Resolve(project.gt_points.file)));
  } else if (project.gt_points.every_s > 0) {
    s->gt_points_ = SampleGtPoints(s->ground_truth_, project.gt_points.every_s, project.gt_points.heading);
  }
  s->results_.resize(project.pipelines.size());
  s->project_ = std::move(project);
  s->info_.open_s = SecondsSince(t_open);
  ReportProgress(progress, 1.0, "opened");
  return s;
}

RunInputs Session::Inputs() const {
  RunInputs in;
  in.log = &log_;
  in.map = map_;
  in.ground_truth = &ground_truth_;
  in.gt_points = &gt_points_;
  in.evaluation = project_.evaluation;
  return in;
}

Expected<std::shared_ptr<const PipelineRun>> Session::Run(const PipelineSpec& spec, const ProgressFn& progress,
                                                          const CancelToken& cancel) const {
  LS_ASSIGN_OR_RETURN(PipelineRun run, RunPipelineOnLog(registry_, spec, Inputs(), progress, cancel));
  return std::shared_ptr<const PipelineRun>(std::make_shared<PipelineRun>(std::move(run)));
}

Expected<std::shared_ptr<const PipelineRun>> Session::RunPipeline(std::size_t index, const ProgressFn& progress,
                                                                  const CancelToken& cancel) {
  if (index >= project_.pipelines.size()) {
    return InvalidArgument("pipeline index " + std::to_string(index) + " out of range (the project has " +
                           std::to_string(project_.pipelines.size()) + ")");
  }
  LS_ASSIGN_OR_RETURN(auto run, Run(project_.pipelines[index], progress, cancel));
  results_[index] = run;
  return run;
}

std::shared_ptr<const PipelineRun> Session::Result(std::size_t index) const {
  return index < results_.size() ? results_[index] : nullptr;
}

void Session::SetResult(std::size_t index, std::shared_ptr<const PipelineRun> run) {
  if (index < results_.size()) results_[index] = std::move(run);
}

}  // namespace locstudio
