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

}  // namespace

Expected<RunResult> RunLocalizer(const SensorLog& log, Localizer& localizer, const InitialPose& initial,
                                 const RunOptions& options, const ProgressFn& progress, const CancelToken& cancel) {
  LS_RETURN_IF_ERROR(localizer.Reset(initial));
  RunResult result;
  result.pipeline = localizer.Name();
  result.trajectory.name = localizer.Name();
  std::vector<double> update_ms;
  int scans = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  const std::size_t n = log.size();
  // Before the initial pose's stamp only the latest odometry reading
  // matters: it becomes the localizer's odometry reference.
  std::size_t first = 0;
  if (initial.stamp) {
    std::optional<std::size_t> last_odometry;
    while (first < n && StampOf(log[first]) < *initial.stamp) {
      if (KindOf(log[first]) == SensorKind::kOdometry) last_odometry = first;
      ++first;
    }
    if (last_odometry) localizer.Process(log[*last_odometry]);
  }
  for (std::size_t i = first; i < n; ++i) {
    const SensorEvent& event = log[i];
    localizer.Process(event);
    if (KindOf(event) != SensorKind::kLaserScan) continue;
    StepDiagnostics d = localizer.Diagnostics();
    d.stamp = StampOf(event);
    if (d.updated && std::isfinite(d.update_time_ms)) update_ms.push_back(d.update_time_ms);
    result.diagnostics.push_back(d);
    if (auto est = localizer.Estimate()) result.trajectory.Add(d.stamp, est->T_map_base);
    if (options.particle_snapshot_every > 0 && scans % options.particle_snapshot_every == 0) {
      auto particles = localizer.Particles();
      if (!particles.empty()) {
        result.snapshots.push_back({d.stamp, Subsample(particles, options.particle_snapshot_max)});
      }
    }
    ++scans;
    if ((scans & 31) == 0) {
      if (cancel.cancelled()) return Cancelled("run of " + localizer.Name() + " cancelled");
      ReportProgress(progress, static_cast<double>(i + 1) / static_cast<double>(n), "localizing");
    }
  }
  ReportProgress(progress, 1.0, "localizing");
  RunTimings& t = result.timings;
  t.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  t.cpu_s = CpuSeconds() - cpu_start;
  t.updates = update_ms.size();
  t.update_median_ms = Percentile(update_ms, 0.5);
  t.update_p95_ms = Percentile(update_ms, 0.95);
  t.log_duration_s = StampToSeconds(log.DurationNs());
  t.real_time_factor = t.total_s > 0 ? t.log_duration_s / t.total_s : 0.0;
  return result;
}

std::string DiagnosticsCsv(const std::vector<StepDiagnostics>& diagnostics) {
  std::ostringstream out;
  out << "stamp_s,updated,update_time_ms,particles,ess,spread_m,spread_deg,emcl_alpha,scan_match_score,rank_ratio,"
         "reset,degenerate,map_agreement,lost,weighed\n";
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
    if (d.weighed >= 0) out << d.weighed;
    out << "\n";
  }
  return out.str();
}

}  // namespace locstudio
