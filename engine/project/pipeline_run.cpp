// One pipeline over one log, then its evaluation.

#include "engine/project/pipeline_run.h"

#include <cmath>
#include <cstdio>

#include "engine/core/config_io.h"
#include "engine/core/parse.h"

namespace locstudio {

Expected<InitialPose> ParseInitialPose(const std::string& text, const Trajectory& gt, const std::string& what) {
  if (text.empty()) return gt.empty() ? InitialPose::Global() : InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp);
  if (text == "global") return InitialPose::Global();
  if (text == "gt") {
    if (gt.empty()) return InvalidArgument(what + " gt: the log has no ground truth; use global or x,y,yaw");
    return InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp);
  }
  const auto f = SplitFields(text, ',');
  if (f.size() == 3) {
    const auto x = ParseDouble(TrimWhitespace(f[0])), y = ParseDouble(TrimWhitespace(f[1])),
               yaw = ParseDouble(TrimWhitespace(f[2]));
    if (x && y && yaw && std::isfinite(*x) && std::isfinite(*y) && std::isfinite(*yaw)) {
      return InitialPose::At(Pose2(*x, *y, *yaw));
    }
  }
  return InvalidArgument(what + ": expected gt, global or x,y,yaw (metres, radians), got '" + text + "'");
}

Status CheckInitialPoseInMap(const InitialPose& init, const OccupancyGrid* map, const std::string& what) {
  if (init.global) return Status::Ok();
  const Eigen::Vector2d p = init.T_map_base.translation();
  char where[96];
  std::snprintf(where, sizeof where, "(%g, %g)", p.x(), p.y());
  if (map == nullptr || map->empty()) {
    if (std::abs(p.x()) <= kMaxCoordinate_m && std::abs(p.y()) <= kMaxCoordinate_m) return Status::Ok();
    return InvalidArgument(what + ": the initial position " + where + " is more than 1e5 m from the origin");
  }
  // In the grid's frame the map spans [0, width * res] x [0, height * res].
  const Eigen::Vector2d q = map->origin().Inverse() * p;
  const double w = map->width() * map->resolution(), h = map->height() * map->resolution();
  const double m = kInitialPoseMargin_m;
  if (q.x() >= -m && q.y() >= -m && q.x() <= w + m && q.y() <= h + m) return Status::Ok();
  const Eigen::Vector2d lo = map->origin() * Eigen::Vector2d(0, 0), hi = map->origin() * Eigen::Vector2d(w, h);
  char span[160];
  std::snprintf(span, sizeof span, "(%g, %g) .. (%g, %g)", lo.x(), lo.y(), hi.x(), hi.y());
  return InvalidArgument(what + ": the initial position " + where + " is outside the map " + span + " by more than " +
                         std::to_string(static_cast<int>(m)) + " m");
}

std::string InitialPoseText(const InitialPose& init) {
  if (init.global) return "global";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f", init.T_map_base.x(), init.T_map_base.y(), init.T_map_base.yaw());
  return buf;
}

Status ApplyParameters(const std::vector<ParamSetting>& params, std::vector<ConfigView>& views,
                       const std::string& source) {
  for (const auto& p : params) {
    ConfigView* view = nullptr;
    for (auto& v : views) {
      if (v.section() == p.section) view = &v;
    }
    Status s;
    if (view == nullptr) {
      std::string known;
      for (const auto& v : views) known += (known.empty() ? "" : ", ") + v.section();
      s = InvalidArgument("unknown parameter section '" + p.section + "' (this pipeline has: " + known + ")");
    } else {
      s = view->SetFromText(p.key, p.value);
    }
    if (!s.ok()) {
      if (!source.empty()) return ParseError(source, p.line, s.message());
      return s;
    }
  }
  return Status::Ok();
}

Expected<std::unique_ptr<LocalizerFactory>> MakeConfiguredFactory(const LocalizerRegistry& registry,
                                                                  const PipelineSpec& spec, const std::string& source) {
  LS_ASSIGN_OR_RETURN(auto factory, registry.MakeFactory(spec.pipeline));
  std::vector<ConfigView> views = factory->Parameters();
  LS_RETURN_IF_ERROR(ApplyParameters(spec.params, views, source));
  return factory;
}

Expected<PipelineRun> RunPipelineOnLog(const LocalizerRegistry& registry, const PipelineSpec& spec,
                                       const RunInputs& inputs, const ProgressFn& progress, const CancelToken& cancel) {
  LS_CHECK(inputs.log != nullptr) << "RunPipelineOnLog without a log";
  const LocalizerEntry* entry = registry.Find(spec.pipeline);
  if (entry == nullptr) return registry.MakeFactory(spec.pipeline).status();
  if (entry->needs_map && !inputs.map) {
    return InvalidArgument("pipeline '" + spec.pipeline + "' (" + spec.name + ") needs a map");
  }
  if (entry->needs_keyframes && (!inputs.hybrid_map || inputs.hybrid_map->keyframes.empty())) {
    return InvalidArgument("pipeline '" + spec.pipeline + "' (" + spec.name +
                           ") needs a hybrid map with keyframes: map.file an .lsmap with a keyframe library, or "
                           "map.keyframes: tour for a simulated input");
  }
  LS_ASSIGN_OR_RETURN(auto factory, MakeConfiguredFactory(registry, spec));
  static const Trajectory kNoGt;
  const Trajectory& gt = inputs.ground_truth != nullptr ? *inputs.ground_truth : kNoGt;

  PipelineRun out;
  out.spec = spec;
  LS_ASSIGN_OR_RETURN(out.initial, ParseInitialPose(spec.init, gt, spec.name + ".init"));
  LS_RETURN_IF_ERROR(CheckInitialPoseInMap(out.initial, inputs.map.get(), spec.name + ".init"));
  out.params_yaml = ConfigToYaml(factory->Parameters(), /*with_comments=*/false);
  LS_ASSIGN_OR_RETURN(auto localizer, factory->Create(inputs.map, spec.seed));
  if (inputs.hybrid_map) LS_RETURN_IF_ERROR(localizer->SetHybridMap(inputs.hybrid_map));
  LS_ASSIGN_OR_RETURN(auto stream, inputs.log->Open());
  LS_ASSIGN_OR_RETURN(out.run, RunLocalizer(*stream, *localizer, out.initial, inputs.run_options, progress, cancel));
  stream.reset();
  out.run.pipeline = spec.name;
  out.run.trajectory.name = spec.name;

  LS_ASSIGN_OR_RETURN(out.lost_track, LostTrackOf(out, inputs));
  if (out.lost_track) out.lost_track->map_corrected = entry->needs_map;
  if (out.lost_track) AnnotateDiagnostics(*out.lost_track, out.run.trajectory, &out.run.diagnostics);
  if (!gt.empty()) {
    if (out.run.trajectory.empty()) {
      out.evaluation_error = "the pipeline produced no pose";
    } else {
      const bool with_points = inputs.gt_points != nullptr && !inputs.gt_points->empty();
      auto eval = Evaluate(gt, out.run.trajectory, inputs.evaluation, with_points ? inputs.gt_points : nullptr);
      if (eval.ok()) {
        out.evaluation = std::move(*eval);
      } else {
        out.evaluation_error = eval.status().message();
      }
    }
  }
  return out;
}

Expected<std::optional<LostTrackResult>> LostTrackOf(const PipelineRun& run, const RunInputs& inputs) {
  if (inputs.log == nullptr || !inputs.map || run.run.trajectory.empty()) return std::optional<LostTrackResult>();
  LS_ASSIGN_OR_RETURN(auto stream, inputs.log->Open());
  LS_ASSIGN_OR_RETURN(LostTrackResult lost, DetectLostTrack(*stream, *inputs.map, run.run.trajectory,
                                                            run.run.diagnostics, inputs.lost_track));
  return std::optional<LostTrackResult>(std::move(lost));
}

Expected<std::vector<std::string>> NonDefaultAssignments(const LocalizerRegistry& registry, const PipelineSpec& spec) {
  LS_ASSIGN_OR_RETURN(auto factory, MakeConfiguredFactory(registry, spec));
  LS_ASSIGN_OR_RETURN(auto defaults, registry.MakeFactory(spec.pipeline));
  const std::vector<ConfigView> views = factory->Parameters(), base = defaults->Parameters();
  std::vector<std::string> out;
  for (std::size_t v = 0; v < views.size(); ++v) {
    for (std::size_t f = 0; f < views[v].fields().size(); ++f) {
      const std::string value = views[v].GetText(views[v].fields()[f]);
      if (value != base[v].GetText(base[v].fields()[f])) {
        out.push_back(views[v].section() + "." + views[v].fields()[f].info->key + "=" + value);
      }
    }
  }
  return out;
}

std::vector<PipelineSpec> DefaultPipelines(const LocalizerRegistry& registry) {
  std::vector<PipelineSpec> specs;
  for (const std::string& name : registry.Names()) {
    const LocalizerEntry* entry = registry.Find(name);
    // A log may have no camera, a map no keyframes: those are named in the project instead.
    if (entry->needs_camera || entry->needs_keyframes) continue;
    PipelineSpec spec;
    spec.name = name;
    spec.pipeline = name;
    spec.init = "";  // the first ground-truth pose, or global without ground truth
    specs.push_back(std::move(spec));
  }
  return specs;
}

}  // namespace locstudio
