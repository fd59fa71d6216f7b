#include "engine/pipeline/lost_track.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/check.h"
#include "maps/distance_field.h"

namespace locstudio {

const FieldTable<LostTrackConfig>& LostTrackConfig::Fields() {
  static const auto table =
      FieldTable<LostTrackConfig>()
          .Double("agreement_tolerance_m", &LostTrackConfig::agreement_tolerance_m, "m", 0.01, 5,
                  "a scan endpoint this close to a mapped obstacle agrees with the map")
          .Double("min_agreement", &LostTrackConfig::min_agreement, "", 0, 1,
                  "a scan whose share of agreeing endpoints is below this does not fit the map at the estimate")
          .Double("max_spread_m", &LostTrackConfig::max_spread_m, "m", 0, 1000,
                  "a particle cloud wider than this (largest position std) holds no single pose")
          .Double("min_duration_s", &LostTrackConfig::min_duration_s, "s", 0, 1e6,
                  "lost stretches shorter than this are not reported")
          .Double("relative_agreement", &LostTrackConfig::relative_agreement, "", 0, 1,
                  "a scan whose agreement is below this times the run's median agreement is lost too")
          .Int("window_scans", &LostTrackConfig::window_scans, "", 1, 1001,
               "the agreement tested at a scan is the median over this many scans centred on it")
          .Double("max_gap_s", &LostTrackConfig::max_gap_s, "s", 0, 1e6,
                  "healthy scans for less than this do not end a lost stretch")

          .Double("whole_run_share", &LostTrackConfig::whole_run_share, "", 0, 1,
                  "lost for at least this share of the run: the whole run is reported lost");
  return table;
}

Status LostTrackConfig::Validate() const { return Status::Ok(); }

namespace {

constexpr std::size_t kMinReturns = 10;  // fewer returns: the scan cannot tell
// A pose and a scan (or a diagnostics row) belong together when their stamps
// are this close: a trajectory read back from a file carries rounded stamps.
constexpr Duration kStampTolerance = 1'000'000;  // 1 ms

// Share of the returns of `scan` at T_map_base within tolerance of an obstacle; NaN
// when the scan has too few returns.
double MapAgreement(const LaserScan& scan, const Pose2& T_map_base, const DistanceField& field, double tolerance_m) {
  const Pose2 T_map_laser = T_map_base * scan.T_base_laser;
  std::size_t returns = 0, agree = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float range = scan.ranges_m[i];
    if (!std::isfinite(range) || range <= scan.range_min_m || range >= scan.range_max_m) continue;
    const double r = static_cast<double>(range);
    const double a = scan.AngleOf(i);
    const Eigen::Vector2d p = T_map_laser * Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    ++returns;
    if (static_cast<double>(field.At(p)) <= tolerance_m) ++agree;
  }
  if (returns < kMinReturns) return std::nan("");
  return static_cast<double>(agree) / static_cast<double>(returns);
}

// The agreement of every pose of `trajectory` with the scan of its stamp
// (the scans in log order, each pose taking the next scan of its stamp), in
// one pass over the stream; the log's first stamp goes to *log_start.
Expected<std::vector<double>> Agreements(SensorStream& stream, const DistanceField& field, const Trajectory& trajectory,
                                         double tolerance_m, Timestamp* log_start) {
  std::vector<double> out;
  out.reserve(trajectory.size());
  const LaserScan* scan = nullptr;  // the stream's current scan, not yet used
  bool first = true;
  const auto next_scan = [&]() {
    scan = nullptr;
    while (const SensorEvent* e = stream.Next()) {
      if (first) *log_start = StampOf(*e);
      first = false;
      if ((scan = std::get_if<LaserScan>(e)) != nullptr) return;
    }
  };
  next_scan();
  for (const auto& pose : trajectory) {
    while (scan != nullptr && scan->stamp < pose.stamp - kStampTolerance) next_scan();
    if (scan != nullptr && scan->stamp <= pose.stamp + kStampTolerance) {
      out.push_back(MapAgreement(*scan, pose.pose.ToPose2(), field, tolerance_m));
      next_scan();
    } else {
      out.push_back(std::nan(""));
    }
  }
  LS_RETURN_IF_ERROR(stream.status());
  return out;
}

// The median of the finite values in [begin, end) (NaN when none).
double Median(std::vector<double>::const_iterator begin, std::vector<double>::const_iterator end) {
  std::vector<double> v;
  for (auto it = begin; it != end; ++it) {
    if (std::isfinite(*it)) v.push_back(*it);
  }
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The spread of the diagnostics entry at each pose's stamp (NaN when none).
std::vector<double> Spreads(const Trajectory& trajectory, const std::vector<StepDiagnostics>& diagnostics) {
  std::vector<double> out;
  out.reserve(trajectory.size());
  std::size_t d = 0;
  for (const auto& pose : trajectory) {
    while (d < diagnostics.size() && diagnostics[d].stamp < pose.stamp - kStampTolerance) ++d;
    const bool found = d < diagnostics.size() && diagnostics[d].stamp <= pose.stamp + kStampTolerance;
    out.push_back(found ? diagnostics[d].spread_m : std::nan(""));
    if (found) ++d;
  }
  return out;
}

// Stretches of consecutive lost scans, merged across healthy gaps shorter
// than max_gap_s, kept from min_duration_s.
std::vector<LostStretch> Stretches(const Trajectory& trajectory, const std::vector<char>& lost,
                                   const LostTrackConfig& c) {
  std::vector<LostStretch> merged;
  for (std::size_t i = 0; i < lost.size(); ++i) {
    if (!lost[i]) continue;
    const Timestamp t = trajectory[i].stamp;
    const bool extend = !merged.empty() && (lost[i - 1] || StampToSeconds(t - merged.back().end) < c.max_gap_s);
    if (extend) {
      merged.back().end = t;
    } else {
      merged.push_back({t, t});
    }
  }
  std::vector<LostStretch> out;
  for (const auto& s : merged) {
    if (s.duration_s() >= c.min_duration_s && s.duration_s() > 0.0) out.push_back(s);
  }
  return out;
}

}  // namespace

LostTrackResult DetectLostTrack(const SensorLog& log, const OccupancyGrid& map, const Trajectory& trajectory,
                                const std::vector<StepDiagnostics>& diagnostics, const LostTrackConfig& config) {
  const auto stream = StreamOf(log);
  auto r = DetectLostTrack(*stream, map, trajectory, diagnostics, config);
  LS_CHECK(r.ok()) << r.status().message();  // a log in memory cannot fail
  return std::move(*r);
}

Expected<LostTrackResult> DetectLostTrack(SensorStream& stream, const OccupancyGrid& map, const Trajectory& trajectory,
                                          const std::vector<StepDiagnostics>& diagnostics, const LostTrackConfig& c) {
  LostTrackResult r;
  if (trajectory.empty() || map.empty()) {
    if (const SensorEvent* e = stream.Next()) r.log_start = StampOf(*e);
    LS_RETURN_IF_ERROR(stream.status());
    return r;
  }
  const DistanceField field(map, 2.0 * c.agreement_tolerance_m);
  LS_ASSIGN_OR_RETURN(r.agreement, Agreements(stream, field, trajectory, c.agreement_tolerance_m, &r.log_start));
  const std::vector<double> spread = Spreads(trajectory, diagnostics);
  const double run_median = Median(r.agreement.begin(), r.agreement.end());
  const double floor = std::max(c.min_agreement, std::isfinite(run_median) ? c.relative_agreement * run_median : 0.0);
  const std::size_t n = trajectory.size(), half = static_cast<std::size_t>(c.window_scans / 2);
  std::vector<char> lost(n, 0);
  std::size_t lost_scans = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto from = r.agreement.begin() + static_cast<std::ptrdiff_t>(i > half ? i - half : 0);
    const auto to = r.agreement.begin() + static_cast<std::ptrdiff_t>(std::min(n, i + half + 1));
    lost[i] = Median(from, to) < floor || spread[i] > c.max_spread_m;  // NaN compares false
    lost_scans += lost[i] ? 1 : 0;
  }
  r.stretches = Stretches(trajectory, lost, c);
  for (const auto& s : r.stretches) r.lost_s += s.duration_s();
  r.run_s = StampToSeconds(trajectory.poses().back().stamp - trajectory[0].stamp);
  r.lost_scan_share = static_cast<double>(lost_scans) / static_cast<double>(lost.size());
  // Without time, the share of lost scans stands in for the share of time.
  const double share = r.run_s > 0.0 ? r.lost_s / r.run_s : r.lost_scan_share;
  r.whole_run_lost = share >= c.whole_run_share;
  return r;
}

void AnnotateDiagnostics(const LostTrackResult& r, const Trajectory& trajectory,
                         std::vector<StepDiagnostics>* diagnostics) {
  std::size_t d = 0, stretch = 0;
  for (std::size_t i = 0; i < trajectory.size() && i < r.agreement.size(); ++i) {
    const Timestamp t = trajectory[i].stamp;
    while (d < diagnostics->size() && (*diagnostics)[d].stamp < t - kStampTolerance) ++d;
    if (d == diagnostics->size()) break;
    StepDiagnostics& row = (*diagnostics)[d];
    if (row.stamp > t + kStampTolerance) continue;
    while (stretch < r.stretches.size() && r.stretches[stretch].end < t) ++stretch;
    row.map_agreement = r.agreement[i];
    row.lost = stretch < r.stretches.size() && r.stretches[stretch].start <= t;
    ++d;
  }
}

std::vector<std::string> LostTrackSummary(const std::string& pipeline, const LostTrackResult& r) {
  std::vector<std::string> lines;
  char buf[256];
  for (const auto& s : r.stretches) {
    std::snprintf(buf, sizeof buf, "%s: track lost %.1f-%.1f s (%.1f s)", pipeline.c_str(),
                  StampToSeconds(s.start - r.log_start), StampToSeconds(s.end - r.log_start), s.duration_s());
    lines.emplace_back(buf);
  }
  if (r.whole_run_lost && !r.map_corrected) {
    std::snprintf(
        buf, sizeof buf,
        "%s: off the map for the whole run (%.0f %% of the scans lost): an odometry, it does not use the "
        "map to correct its drift; compare it over its first metres (drift per 10 m) or use a map-based pipeline",
        pipeline.c_str(), 100.0 * r.lost_scan_share);
    lines.emplace_back(buf);
  } else if (r.whole_run_lost) {
    std::snprintf(buf, sizeof buf,
                  "%s: track lost for the whole run (%.0f %% of the scans lost); "
                  "the parameters do not suit this log: give a parameter file (--params, e.g. "
                  "projects/carmen/params.yaml for the CARMEN logs) or tune the motion and laser models",
                  pipeline.c_str(), 100.0 * r.lost_scan_share);
    lines.emplace_back(buf);
  }
  if (lines.empty()) lines.push_back(pipeline + ": track held");
  return lines;
}

std::string LostTrackCsv(const LostTrackResult& r) {
  std::string out = "start_s,end_s,duration_s\n";
  char buf[128];
  for (const auto& s : r.stretches) {
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f\n", StampToSeconds(s.start - r.log_start),
                  StampToSeconds(s.end - r.log_start), s.duration_s());
    out += buf;
  }
  return out;
}

}  // namespace locstudio
