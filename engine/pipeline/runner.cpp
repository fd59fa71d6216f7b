#include "engine/pipeline/runner.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <sstream>

namespace locstudio {

namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::vector<PoseSample> Subsample(const std::vector<PoseSample>& all, int max_count) {
  if (max_count <= 0 || all.size() <= static_cast<std::size_t>(max_count)) return all;
  std::vector<PoseSample> out;
  out.reserve(static_cast<std::size_t>(max_count));
  const double step = static_cast<double>(all.size()) / max_count;
  for (int i = 0; i < max_count; ++i) out.push_back(all[static_cast<std::size_t>(i * step)]);
  return out;
}

// Past `kept` snapshots, every other one is dropped and the interval
// doubles, so a long run keeps between kept/2 and kept, evenly spread.
void ThinSnapshots(int kept, int* every, std::vector<ParticleSnapshot>* snapshots) {
  if (kept <= 1 || snapshots->size() <= static_cast<std::size_t>(kept)) return;
  std::vector<ParticleSnapshot> thinned;
  for (std::size_t i = 0; i < snapshots->size(); i += 2) thinned.push_back(std::move((*snapshots)[i]));
  *snapshots = std::move(thinned);
  *every *= 2;
}

void KeepFeatures(const FrameFeatures* features, int max_marks, RunResult* result) {
  if (features == nullptr) return;
  FrameFeatures kept = *features;
  if (max_marks >= 0 && kept.marks.size() > static_cast<std::size_t>(max_marks)) {
    // Inliers first, so the subset shows what the estimate rests on.
    std::stable_sort(kept.marks.begin(), kept.marks.end(),
                     [](const FeatureMark& a, const FeatureMark& b) { return a.state > b.state; });
    kept.marks.resize(static_cast<std::size_t>(max_marks));
  }
  result->features.push_back(std::move(kept));
}

}  // namespace

Expected<RunResult> RunLocalizer(SensorStream& stream, Localizer& localizer, const InitialPose& initial,
                                 const RunOptions& options, const ProgressFn& progress, const CancelToken& cancel) {
  LS_RETURN_IF_ERROR(localizer.SetLogInfo(stream.info()));
  LS_RETURN_IF_ERROR(localizer.Reset(initial));
  RunResult result;
  result.pipeline = localizer.Name();
  result.trajectory.name = localizer.Name();
  std::vector<double> update_ms;
  int scans = 0;
  int snapshot_every = options.particle_snapshot_every;
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  std::optional<Timestamp> first_stamp;
  Timestamp last_stamp = 0;
  // Before the initial pose's stamp only the latest odometry reading
  // matters: it becomes the localizer's odometry reference.
  std::optional<Odometry> last_odometry;
  bool started = !initial.stamp.has_value();
  const SensorKind step_kind = localizer.StepKind();
  while (const SensorEvent* event = stream.Next()) {
    const Timestamp stamp = StampOf(*event);
    if (!first_stamp) first_stamp = stamp;
    last_stamp = stamp;
    if (!started) {
      if (stamp < *initial.stamp) {
        if (const auto* o = std::get_if<Odometry>(event)) last_odometry = *o;
        continue;
      }
      started = true;
      if (last_odometry) localizer.Process(SensorEvent(*last_odometry));
    }
    localizer.Process(*event);
    if (KindOf(*event) != step_kind) continue;
    StepDiagnostics d = localizer.Diagnostics();
    d.stamp = stamp;
    if (d.updated && std::isfinite(d.update_time_ms)) update_ms.push_back(d.update_time_ms);
    result.diagnostics.push_back(d);
    if (auto est = localizer.Estimate()) {
      // The 6-DoF pose where the localizer has one (visual odometry, the EKF).
      if (est->T_map_base_3d) {
        result.trajectory.Add(d.stamp, *est->T_map_base_3d);
      } else {
        result.trajectory.Add(d.stamp, est->T_map_base);
      }
    }
    if (options.keep_features) KeepFeatures(localizer.LastFeatures(), options.features_max_per_frame, &result);
    if (snapshot_every > 0 && scans % snapshot_every == 0) {
      auto particles = localizer.Particles();
      if (!particles.empty()) {
        result.snapshots.push_back({d.stamp, Subsample(particles, options.particle_snapshot_max)});
      }
      ThinSnapshots(options.particle_snapshots_kept, &snapshot_every, &result.snapshots);
    }
    ++scans;
    if ((scans & 31) == 0) {
      if (cancel.cancelled()) return Cancelled("run of " + localizer.Name() + " cancelled");
      ReportProgress(progress, stream.Fraction(), "localizing");
    }
  }
  LS_RETURN_IF_ERROR(stream.status());
  ReportProgress(progress, 1.0, "localizing");
  if (const auto* attempts = localizer.RelocAttempts()) result.relocalizations = *attempts;
  RunTimings& t = result.timings;
  t.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  t.cpu_s = CpuSeconds() - cpu_start;
  t.updates = update_ms.size();
  t.update_median_ms = Percentile(update_ms, 0.5);
  t.update_p95_ms = Percentile(update_ms, 0.95);
  t.log_duration_s = first_stamp ? StampToSeconds(last_stamp - *first_stamp) : 0.0;
  t.real_time_factor = t.total_s > 0 ? t.log_duration_s / t.total_s : 0.0;
  return result;
}

Expected<RunResult> RunLocalizer(const SensorLog& log, Localizer& localizer, const InitialPose& initial,
                                 const RunOptions& options, const ProgressFn& progress, const CancelToken& cancel) {
  const auto stream = StreamOf(log);
  return RunLocalizer(*stream, localizer, initial, options, progress, cancel);
}

std::string DiagnosticsCsv(const std::vector<StepDiagnostics>& diagnostics) {
  std::ostringstream out;
  out << "stamp_s,updated,update_time_ms,particles,ess,spread_m,spread_deg,emcl_alpha,scan_match_score,rank_ratio,"
         "reset,degenerate,map_agreement,lost,weighed,features,matches,inliers,ransac_iterations,nis,tracking_failed,"
         "people,consensus_mode,flow_direction,flow_velocity,flow_corrected,"
         "loe_x,loe_y,loe_yaw_deg,pl_x,pl_y,pl_yaw_deg,voe_x,voe_y,voe_yaw_deg\n";
  auto num = [&](double v) {
    if (std::isfinite(v)) out << v;
    out << ",";
  };
  for (const auto& d : diagnostics) {
    out << FormatSeconds(d.stamp, 6) << "," << (d.updated ? 1 : 0) << ",";
    num(d.update_time_ms);
    if (d.particles >= 0) out << d.particles;
    out << ",";
    num(d.ess);
    num(d.spread_m);
    num(std::isfinite(d.spread_rad) ? d.spread_rad * 180.0 / M_PI : d.spread_rad);
    num(d.emcl_alpha);
    num(d.scan_match_score);
    num(d.rank_ratio);
    out << (d.reset ? 1 : 0) << "," << (d.degenerate ? 1 : 0) << ",";
    num(d.map_agreement);
    out << (d.lost ? 1 : 0) << ",";
    auto count = [&](int v) {
      if (v >= 0) out << v;
      out << ",";
    };
    count(d.weighed);
    count(d.features);
    count(d.matches);
    count(d.inliers);
    count(d.ransac_iterations);
    num(d.nis);
    out << (d.tracking_failed ? 1 : 0) << ",";
    // The consensus filter (VACF paper, Algorithms 1-3); the inputs' yaw in degrees.
    count(d.people);
    count(d.consensus_mode);
    count(d.flow_direction);
    num(d.flow_velocity);
    out << (d.flow_corrected ? 1 : 0);
    for (const auto& in : d.inputs) {
      out << ",";
      if (std::isfinite(in.x)) out << in.x;
      out << ",";
      if (std::isfinite(in.y)) out << in.y;
      out << ",";
      if (std::isfinite(in.yaw)) out << in.yaw * 180.0 / M_PI;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace locstudio
