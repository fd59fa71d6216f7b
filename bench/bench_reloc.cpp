// Speed of relocalization from the keyframe library (engine/reloc/
// relocalizer.h; Chen et al., "A Study of Sensor-Fusion Mechanism for
// Mobile Robot Global Localization", Secs. 5-6): the issue's figure is
// detection -> accepted pose within 100 ms with a 2 000-keyframe map.
//
// World: the office of projects/office-kidnap (kidnaps left out), seed 1.
// Libraries, built once per process and cached in the temp directory as
// .lsmap files (delete them to rebuild):
//   /391:  the mapping tour with the camera at 5 Hz and the default keyframe
//          rule (the library of tests/pipeline/reloc_kidnap_test.cpp);
//   /2000: the same tour with the camera at 12 Hz and a dense rule (every
//          0.05 m, 2 degrees or 0.1 s), 2 000 of its keyframes taken evenly
//          over the whole tour when it has more.
// The keyframes are kept without their images (relocalization reads their
// GIST, ORB features and 3-D points only), so the cache stays small.
// Query frames: the camera at 7 Hz on the same tour (the same seed: the
// walls' textures follow it), each with the scan at or just before it; a
// frame within 20 ms of a keyframe's stamp is left out. 40 of them, spread
// over the tour, replayed in turn (the observe and attempt benchmarks take
// each once per repetition).
//
//   BM_RelocObserve/<lib>: Observe (GIST + retrieval + clustering);
//   BM_RelocAttempt/<lib>: the whole attempt of a lost robot (current =
//     nullptr) on the frame's observation; counters: the attempt record's
//     mean ms per step (gist, retrieval, cluster, orb, pnp, scan) and
//     detect_to_pose_ms (RelocAttempt::total_ms: Observe + Attempt), the
//     share accepted and the share of accepted poses within 0.3 m / 10 deg
//     of the truth, clusters per attempt;
//   BM_Gist: the query's GIST; BM_Retrieval/<lib>: TopN (n = 10) and
//     Farthest over the library; BM_OrbDetect: the query's ORB (500);
//   BM_RefineAgainstKeyframe/<lib>: one ORB + PnP refinement against the
//     query's best retrieved keyframe;
//   BM_ScanRefine/<lib>: the LiDAR refinement (grid of sparse Scan2Map
//     scores) of one candidate, the best keyframe's pose.
//
// Medians: --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/format.h"
#include "engine/reloc/relocalizer.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/gist_index.h"
#include "engine/vision/keyframe_builder.h"
#include "engine/vision/keyframe_pnp.h"
#include "maps/lsmap_file.h"

namespace locstudio {
namespace {

constexpr int kSeed = 1;
constexpr std::size_t kQueries = 40;
constexpr std::size_t kDenseKeyframes = 2000;

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "bench_reloc: %s\n", what.c_str());
  std::exit(1);
}

Scenario Tour(double camera_hz) {
  const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
  const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_RELOC_BENCH_SOURCE_DIR;
  auto sc = LoadScenarioFile((root / "projects" / "office-kidnap" / "scenario.yaml").string());
  if (!sc.ok()) Die(sc.status().ToString());
  Scenario s = *sc;
  s.kidnaps.clear();
  s.settings.seed = kSeed;
  s.camera.enabled = true;
  s.camera.rate_hz = camera_hz;
  s.settings.duration_s = RobotMotion::Plan(s).PathEndTime() + 1.0;
  return s;
}

HybridMap BuildLibrary(bool dense) {
  auto sim = Simulate(Tour(dense ? 12.0 : 5.0));
  if (!sim.ok()) Die(sim.status().ToString());
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  KeyframeBuilderConfig rule;
  if (dense) {
    rule.min_distance_m = 0.05;
    rule.min_rotation_deg = 2.0;
    rule.min_interval_s = 0.1;
  }
  auto log = std::make_shared<const SensorLog>(std::move(sim->log));
  auto library = BuildKeyframeLibrary(*InMemoryLogSource(log), gt, rule);
  if (!library.ok()) Die(library.status().ToString());
  HybridMap map;
  map.grids[kLocalizationGrid] = sim->world_grid;
  std::vector<Keyframe>& all = library->keyframes;
  const std::size_t n = dense ? std::min(all.size(), kDenseKeyframes) : all.size();
  for (std::size_t i = 0; i < n; ++i) {
    Keyframe kf = std::move(all[i * all.size() / n]);  // spread over the whole tour
    kf.rgb_png.clear();                                // relocalization reads GIST, ORB and points only
    kf.depth_png.clear();
    map.keyframes.push_back(std::move(kf));
  }
  return map;
}

struct Library {
  std::shared_ptr<const HybridMap> map;
  std::shared_ptr<const OccupancyGrid> grid;
};

const Library& LibraryOf(int keyframes) {
  static std::map<int, Library> cache;
  auto it = cache.find(keyframes);
  if (it != cache.end()) return it->second;
  const bool dense = keyframes > 391;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (std::string("locstudio_bench_reloc_") + (dense ? "dense" : "tour") +
                                                "_seed" + std::to_string(kSeed) + "_v2.lsmap");
  Library lib;
  auto read = ReadLsmap(path.string());
  if (!read.ok() && std::filesystem::exists(path)) {
    std::fprintf(stderr, "bench_reloc: %s\n", read.status().ToString().c_str());
  }
  if (read.ok()) {
    lib.map = std::make_shared<const HybridMap>(std::move(*read));
  } else {
    std::fprintf(stderr, "bench_reloc: building the %s library (cached in %s)\n", dense ? "dense" : "tour",
                 path.string().c_str());
    HybridMap built = BuildLibrary(dense);
    Status s = WriteLsmap(path.string(), built);
    if (!s.ok()) std::fprintf(stderr, "bench_reloc: not cached: %s\n", s.ToString().c_str());
    lib.map = std::make_shared<const HybridMap>(std::move(built));
  }
  lib.grid = std::make_shared<const OccupancyGrid>(*lib.map->Grid(kLocalizationGrid));
  std::fprintf(stderr, "bench_reloc: library of %zu keyframes\n", lib.map->keyframes.size());
  return cache.emplace(keyframes, std::move(lib)).first->second;
}

struct Query {
  std::shared_ptr<const Image> rgb;
  LaserScan scan;
  Timestamp stamp = 0;
  Pose2 truth;
};

struct Queries {
  std::vector<Query> frames;
  CameraInfo camera;
  Pose3 T_base_camera;
};

bool NearKeyframe(const std::vector<Timestamp>& stamps, Timestamp t) {
  auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  const double tol = 0.02;
  if (it != stamps.end() && StampToSeconds(*it - t) < tol) return true;
  return it != stamps.begin() && StampToSeconds(t - *std::prev(it)) < tol;
}

const Queries& QueryFrames() {
  static const Queries queries = [] {
    std::vector<Timestamp> stamps;
    for (int n : {391, 2000}) {
      for (const Keyframe& kf : LibraryOf(n).map->keyframes) stamps.push_back(kf.stamp);
    }
    std::sort(stamps.begin(), stamps.end());
    auto sim = Simulate(Tour(7.0));
    if (!sim.ok()) Die(sim.status().ToString());
    const Trajectory gt = GroundTruthTrajectory(sim->log);
    Queries q;
    q.camera = sim->log.camera;
    q.T_base_camera = *sim->log.ExtrinsicsOf("camera", "camera");
    std::vector<const LaserScan*> scans = sim->log.All<LaserScan>();
    std::vector<Query> all;
    std::size_t next_scan = 0;
    const LaserScan* latest = nullptr;
    sim->log.ForEach<RgbdFrame>([&](const RgbdFrame& frame) {
      while (next_scan < scans.size() && scans[next_scan]->stamp <= frame.stamp) latest = scans[next_scan++];
      const auto truth = gt.At(frame.stamp);
      if (latest == nullptr || !truth || NearKeyframe(stamps, frame.stamp)) return;
      all.push_back({*frame.Rgb(), *latest, frame.stamp, truth->ToPose2()});
    });
    if (all.size() < kQueries) Die("too few query frames");
    for (std::size_t i = 0; i < kQueries; ++i) q.frames.push_back(all[i * all.size() / kQueries]);
    return q;
  }();
  return queries;
}

std::unique_ptr<Relocalizer> MakeRelocalizer(const Library& lib) {
  auto r = Relocalizer::Create(lib.map, lib.grid, RelocalizerConfig{});
  if (!r.ok()) Die(r.status().ToString());
  return std::move(*r);
}

void BM_RelocObserve(benchmark::State& state) {
  const Library& lib = LibraryOf(static_cast<int>(state.range(0)));
  const Queries& q = QueryFrames();
  auto reloc = MakeRelocalizer(lib);
  std::size_t i = 0;
  double gist = 0, retrieval = 0, cluster = 0;
  for (auto _ : state) {
    const Query& f = q.frames[i++ % q.frames.size()];
    auto obs = reloc->Observe(*f.rgb, f.stamp);
    if (!obs.ok()) return state.SkipWithError(obs.status().ToString().c_str());
    gist += obs->gist_ms, retrieval += obs->retrieval_ms, cluster += obs->cluster_ms;
  }
  const double n = static_cast<double>(std::max<std::size_t>(i, 1));
  state.counters["gist_ms"] = gist / n;
  state.counters["retrieval_ms"] = retrieval / n;
  state.counters["cluster_ms"] = cluster / n;
}
BENCHMARK(BM_RelocObserve)->Arg(391)->Arg(2000)->Iterations(kQueries)->Unit(benchmark::kMillisecond);

bool Right(const Pose2& est, const Pose2& truth) {
  return (est.translation() - truth.translation()).norm() < 0.3 &&
         std::abs(AngleDiff(est.yaw(), truth.yaw())) < 10.0 * M_PI / 180.0;
}

// A wrong accepted pose, with every candidate, on stderr: what the
// relocalizer saw when it went wrong.
void ReportWrong(int keyframes, std::size_t query, const RelocAttempt& a, const Pose2& truth) {
  const auto off = [&](const Pose2& p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f m and %.1f deg off", (p.translation() - truth.translation()).norm(),
                  std::abs(AngleDiff(p.yaw(), truth.yaw())) * 180.0 / M_PI);
    return std::string(buf);
  };
  std::fprintf(stderr, "bench_reloc: %d keyframes, query %zu: accepted %s: %s\n", keyframes, query, off(a.pose).c_str(),
               a.reason.c_str());
  for (const RelocCandidate& c : a.candidates) {
    std::fprintf(stderr, "  candidate keyframe %zu: d_nrs %.2f, %d PnP inliers, scan fit %.3f, %s\n",
                 c.keyframe.keyframe, c.keyframe.d_nrs, c.pnp_inliers, c.scan.mean(), off(c.pose).c_str());
  }
}

void BM_RelocAttempt(benchmark::State& state) {
  const Library& lib = LibraryOf(static_cast<int>(state.range(0)));
  const Queries& q = QueryFrames();
  auto reloc = MakeRelocalizer(lib);
  std::vector<RelocObservation> observations;
  for (const Query& f : q.frames) observations.push_back(*reloc->Observe(*f.rgb, f.stamp));
  std::size_t i = 0;
  std::map<std::string, double> sum;
  double accepted = 0, right = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % q.frames.size();
    const Query& f = q.frames[k];
    const RelocAttempt a = reloc->Attempt(observations[k], *f.rgb, q.camera, q.T_base_camera, f.scan, nullptr, "bench");
    sum["gist_ms"] += a.observation.gist_ms;
    sum["retrieval_ms"] += a.observation.retrieval_ms;
    sum["cluster_ms"] += a.observation.cluster_ms;
    sum["orb_ms"] += a.orb_ms;
    sum["pnp_ms"] += a.pnp_ms;
    sum["scan_ms"] += a.scan_ms;
    sum["detect_to_pose_ms"] += a.total_ms;
    sum["clusters"] += static_cast<double>(a.candidates.size());
    if (!a.accepted) continue;
    ++accepted;
    if (Right(a.pose, f.truth)) {
      ++right;
    } else if (i <= q.frames.size()) {  // each wrong pose once, not at every pass over the frames
      ReportWrong(static_cast<int>(state.range(0)), k, a, f.truth);
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(i, 1));
  for (const auto& [name, total] : sum) state.counters[name] = total / n;
  state.counters["accepted"] = accepted / n;
  state.counters["right"] = accepted > 0 ? right / accepted : 0.0;
}
BENCHMARK(BM_RelocAttempt)->Arg(391)->Arg(2000)->Iterations(kQueries)->Unit(benchmark::kMillisecond);

void BM_Gist(benchmark::State& state) {
  const Queries& q = QueryFrames();
  auto gist = GistExtractor::Create(GistConfig{});
  if (!gist.ok()) return state.SkipWithError(gist.status().ToString().c_str());
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(gist->Compute(*q.frames[i++ % q.frames.size()].rgb));
}
BENCHMARK(BM_Gist)->Unit(benchmark::kMillisecond);

std::vector<std::vector<float>> QueryGists() {
  const GistExtractor gist = GistExtractor::Create(GistConfig{}).value();
  std::vector<std::vector<float>> out;
  for (const Query& f : QueryFrames().frames) {
    const GistDescriptor g = gist.Compute(*f.rgb).value();
    out.emplace_back(g.values.begin(), g.values.end());
  }
  return out;
}

void BM_Retrieval(benchmark::State& state) {
  const Library& lib = LibraryOf(static_cast<int>(state.range(0)));
  GistIndex index(static_cast<int>(kKeyframeGistSize));
  for (std::size_t k = 0; k < lib.map->keyframes.size(); ++k) {
    (void)index.Add(lib.map->keyframes[k].gist, static_cast<std::int64_t>(k));
  }
  const std::vector<std::vector<float>> gists = QueryGists();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::vector<float>& g = gists[i++ % gists.size()];
    benchmark::DoNotOptimize(index.TopN(g, 10));
    benchmark::DoNotOptimize(index.Farthest(g));
  }
  state.SetLabel(GistIndex::HasFastPath() ? "7-bit first pass" : "exact pass");
}
BENCHMARK(BM_Retrieval)->Arg(391)->Arg(2000)->Unit(benchmark::kMicrosecond);

KeyframeBuilderConfig OrbConfig() {
  KeyframeBuilderConfig orb;
  orb.orb_features = RelocalizerConfig{}.orb_features;
  return orb;
}

void BM_OrbDetect(benchmark::State& state) {
  const Queries& q = QueryFrames();
  const KeyframeBuilderConfig orb = OrbConfig();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(DetectOrbFeatures(*q.frames[i++ % q.frames.size()].rgb, orb));
}
BENCHMARK(BM_OrbDetect)->Unit(benchmark::kMillisecond);

// Per query: its ORB features and its best retrieved keyframe.
struct Prepared {
  std::vector<OrbFeatures> orb;
  std::vector<std::size_t> best;
};

Prepared Prepare(const Library& lib) {
  auto reloc = MakeRelocalizer(lib);
  Prepared p;
  for (const Query& f : QueryFrames().frames) {
    p.orb.push_back(DetectOrbFeatures(*f.rgb, OrbConfig()));
    p.best.push_back(reloc->Observe(*f.rgb, f.stamp)->top.front().keyframe);
  }
  return p;
}

void BM_RefineAgainstKeyframe(benchmark::State& state) {
  const Library& lib = LibraryOf(static_cast<int>(state.range(0)));
  const Queries& q = QueryFrames();
  const Prepared p = Prepare(lib);
  std::size_t i = 0;
  double refined = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % q.frames.size();
    auto r = RefineAgainstKeyframe(p.orb[k], q.camera, q.T_base_camera, lib.map->keyframes[p.best[k]],
                                   RelocalizerConfig{}.pnp);
    refined += r.ok() && r->refined ? 1 : 0;
  }
  state.counters["refined"] = refined / static_cast<double>(std::max<std::size_t>(i, 1));
}
BENCHMARK(BM_RefineAgainstKeyframe)->Arg(391)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_ScanRefine(benchmark::State& state) {
  const Library& lib = LibraryOf(static_cast<int>(state.range(0)));
  const Queries& q = QueryFrames();
  const Prepared p = Prepare(lib);
  auto reloc = MakeRelocalizer(lib);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % q.frames.size();
    Scan2MapScore score;
    benchmark::DoNotOptimize(
        reloc->RefineByScan(q.frames[k].scan, lib.map->keyframes[p.best[k]].T_map_base.ToPose2(), 0, &score));
  }
}
BENCHMARK(BM_ScanRefine)->Arg(391)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
