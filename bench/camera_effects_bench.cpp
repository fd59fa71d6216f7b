// The simulated camera's VO failure modes (engine/sim/camera_effects.h):
// what they cost and what they do to the features a visual odometry gets.
//
// BM_FinishEffects: CameraSim::Finish on one 640 x 480 frame of the
// fast-textureless preset (the worker-thread stage: effects + noise), by
// what is on (the label). BM_FastTexturelessRun: the whole 125 s preset
// simulated in memory, camera effects off (0) or as in the preset (1).
//
// BM_FastTexturelessFeatures: along the preset's run (every 3rd frame), the
// GFTT corners (cv::goodFeaturesToTrack, up to 1000, quality 0.01, min
// distance 7) that have valid depth, with the preset's blur and without
// (exposure 0, the rest unchanged), printed as percentiles for frames in
// turns (|omega| > 0.3 rad/s), frames on straights that see a textured
// stretch (at least 4 of 64 horizon rays hit one within 10 m and 75 degrees
// of incidence) and the other, plain, straight frames.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

Scenario LoadPresetOrDie(const std::string& name) {
  const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
  const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_BENCH_SOURCE_DIR;
  auto sc = LoadScenarioFile((root / "projects" / name / "scenario.yaml").string());
  if (!sc.ok()) {
    std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
    std::exit(1);
  }
  return *sc;
}

std::unique_ptr<CameraSim> MakeCamera(const CameraSettings& s, const World& world) {
  return CameraSim::Create(s, world, "plain", 1, 2, OffscreenContext::GetProcFn()).value();
}

// Arg: 0 noise only, 1 blur in a turn (v 1.2 m/s, omega 1.2 rad/s), 2 blur
// on a straight at 1.5 m/s, 3 invalid depth only, 4 everything in a turn,
// 5 the lens blur only.
void BM_FinishEffects(benchmark::State& state) {
  const Scenario sc = LoadPresetOrDie("fast-textureless");
  const World world = BuildWorld(sc).value();
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  CameraSettings s = sc.camera;
  const int mode = static_cast<int>(state.range(0));
  if (mode == 0 || mode == 3 || mode == 5) s.exposure_s = 0.0;
  if (mode <= 2 || mode == 5) s.max_incidence_deg = s.dark_level = 0.0;
  if (mode != 4 && mode != 5) s.psf_sigma_px = 0.0;
  const BaseVelocity velocity = mode == 2 ? BaseVelocity{1.5, 0.0} : BaseVelocity{1.2, 1.2};
  auto cam = MakeCamera(s, world);
  const Pose2 pose(10.0, 1.25, 0.0);  // the bottom straight, a textured stretch ahead
  const CameraSim::Rendered rendered = cam->Render(0, pose, {}, velocity).value();
  for (auto _ : state) {
    RgbdFrame frame = cam->Finish(rendered);
    benchmark::DoNotOptimize(frame);
  }
  static const char* const kLabels[] = {"noise only",    "blur, turn", "blur, straight",
                                        "invalid depth", "all, turn",  "lens blur"};
  state.SetLabel(kLabels[mode]);
}

void BM_FastTexturelessRun(benchmark::State& state) {
  Scenario sc = LoadPresetOrDie("fast-textureless");
  if (state.range(0) == 0) {
    sc.camera.psf_sigma_px = sc.camera.exposure_s = sc.camera.max_incidence_deg = sc.camera.dark_level = 0.0;
  }
  std::size_t frames = 0;
  for (auto _ : state) {
    auto r = Simulate(sc);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      break;
    }
    frames = r->log.Count(SensorKind::kRgbd);
  }
  state.counters["frames"] = static_cast<double>(frames);
  state.SetLabel(state.range(0) == 0 ? "effects off" : "effects on");
}

// Distance along the ray to the nearest wall and that wall's index (-1: none).
std::pair<double, int> CastOnWalls(const std::vector<WallSegment>& walls, const Eigen::Vector2d& o,
                                   const Eigen::Vector2d& d) {
  double best = 1e9;
  int hit = -1;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Eigen::Vector2d e = walls[i].b - walls[i].a, w = walls[i].a - o;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::fabs(den) < 1e-12) continue;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den, s = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 1e-6 && s >= 0.0 && s <= 1.0 && t < best) best = t, hit = static_cast<int>(i);
  }
  return {best, hit};
}

bool SeesTexture(const std::vector<WallSegment>& walls, const Pose3& T_world_camera, const CameraInfo& k) {
  const Eigen::Vector2d o = T_world_camera.translation().head<2>();
  int hits = 0;
  for (int i = 0; i < 64; ++i) {
    const double x = ((i + 0.5) * k.width / 64.0 - k.cx) / k.fx;
    const Eigen::Vector3d ray = T_world_camera.rotation() * Eigen::Vector3d(x, 0.0, 1.0);
    const Eigen::Vector2d d = ray.head<2>().normalized();
    const auto [t, wall] = CastOnWalls(walls, o, d);
    if (wall < 0 || walls[wall].appearance != "textured") continue;
    const Eigen::Vector2d e = (walls[wall].b - walls[wall].a).normalized();
    const double cos_incidence = std::fabs(d.x() * e.y() - d.y() * e.x());
    if (t * ray.z() < 10.0 && cos_incidence > std::cos(75.0 * M_PI / 180.0)) ++hits;
  }
  return hits >= 4;
}

// A GFTT corner whose smaller structure-tensor eigenvalue
// (cv::cornerMinEigenVal, block 3, Sobel 3: about (contrast / 255)^2 / 30
// at a clean corner) is at least this: above what the colour noise alone
// gives (sigma 2 levels: under 1e-5), as a corner of ~10 grey levels of
// contrast has. GFTT's quality level is relative to the frame's strongest
// corner, so in a featureless or blurred frame it also returns noise.
constexpr float kMinEigenAbsolute = 3e-4f;

struct Corners {
  int with_depth = 0;      // GFTT corners with valid depth
  int above_noise = 0;     // of those, the ones with kMinEigenAbsolute
  float strongest = 0.0f;  // the frame's largest min-eigenvalue
};

Corners CornersWithDepth(const RgbdFrame& frame) {
  const Image& rgb = **frame.Rgb();
  const Image& depth = **frame.Depth();
  cv::Mat colour(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::Mat gray, eig;
  cv::cvtColor(colour, gray, cv::COLOR_RGB2GRAY);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray, corners, 1000, 0.01, 7);
  cv::cornerMinEigenVal(gray, eig, 3, 3);
  const auto* raw = reinterpret_cast<const std::uint16_t*>(depth.data.data());
  Corners out;
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(eig, &lo, &hi);
  out.strongest = static_cast<float>(hi);
  for (const auto& c : corners) {
    const int u = std::clamp(static_cast<int>(std::lround(c.x)), 0, depth.width - 1);
    const int v = std::clamp(static_cast<int>(std::lround(c.y)), 0, depth.height - 1);
    if (raw[static_cast<std::size_t>(v) * depth.width + u] == 0) continue;
    ++out.with_depth;
    if (eig.at<float>(v, u) >= kMinEigenAbsolute) ++out.above_noise;
  }
  return out;
}

double Percentile(std::vector<int> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

void Report(const char* what, const std::vector<int>& counts) {
  const long few = std::count_if(counts.begin(), counts.end(), [](int c) { return c < 20; });
  std::printf("  %-22s frames %4zu  p10 %4.0f  p50 %4.0f  p90 %4.0f  under 20: %5.1f %%\n", what, counts.size(),
              Percentile(counts, 0.1), Percentile(counts, 0.5), Percentile(counts, 0.9),
              counts.empty() ? 0.0 : 100.0 * static_cast<double>(few) / static_cast<double>(counts.size()));
}

// LOCSTUDIO_DUMP_PPM=DIR: the frames at the stamps of LOCSTUDIO_DUMP_AT
// (seconds, comma-separated) as DIR/<t>_{sharp,blur}.ppm, to look at.
void DumpPpm(const std::string& path, const Image& rgb) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fprintf(f, "P6\n%d %d\n255\n", rgb.width, rgb.height);
  std::fwrite(rgb.data.data(), 1, rgb.data.size(), f);
  std::fclose(f);
}

void BM_DumpFrames(benchmark::State& state) {
  const char* dir = std::getenv("LOCSTUDIO_DUMP_PPM");
  const char* at = std::getenv("LOCSTUDIO_DUMP_AT");
  if (dir == nullptr || at == nullptr) {
    state.SkipWithError("set LOCSTUDIO_DUMP_PPM and LOCSTUDIO_DUMP_AT");
    return;
  }
  const Scenario sc = LoadPresetOrDie("fast-textureless");
  const World world = BuildWorld(sc).value();
  const RobotMotion motion = RobotMotion::Plan(sc);
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  CameraSettings sharp = sc.camera;
  sharp.exposure_s = 0.0;
  auto blur_cam = MakeCamera(sc.camera, world), sharp_cam = MakeCamera(sharp, world);
  for (auto _ : state) {
    std::string list = at;
    for (std::size_t pos = 0; pos < list.size();) {
      const std::size_t comma = std::min(list.find(',', pos), list.size());
      const double t = std::atof(list.substr(pos, comma - pos).c_str());
      pos = comma + 1;
      const MotionState st = motion.StateAt(t);
      const BaseVelocity vel{st.v_mps, st.omega_rps};
      const std::string base = std::string(dir) + "/" + list.substr(0, 0) + std::to_string(t);
      const RgbdFrame fs = sharp_cam->Capture(0, st.T_world_base, {}, vel).value();
      const RgbdFrame fb = blur_cam->Capture(0, st.T_world_base, {}, vel).value();
      {
        Image marked = **fs.Rgb();
        cv::Mat colour(marked.height, marked.width, CV_8UC3, marked.data.data());
        cv::Mat gray;
        cv::cvtColor(colour, gray, cv::COLOR_RGB2GRAY);
        std::vector<cv::Point2f> corners;
        cv::goodFeaturesToTrack(gray, corners, 1000, 0.01, 7);
        for (const auto& c : corners) cv::circle(colour, c, 3, cv::Scalar(255, 0, 0), 1);
        DumpPpm(base + "_sharp_corners.ppm", marked);
      }
      DumpPpm(base + "_sharp.ppm", **fs.Rgb());
      DumpPpm(base + "_blur.ppm", **fb.Rgb());
      const Corners cs = CornersWithDepth(fs), cb = CornersWithDepth(fb);
      std::printf("t %.2f v %.2f omega %.2f  sharp %d (%d above noise, strongest %g)  blur %d (%d, %g)\n", t, st.v_mps,
                  st.omega_rps, cs.with_depth, cs.above_noise, static_cast<double>(cs.strongest), cb.with_depth,
                  cb.above_noise, static_cast<double>(cb.strongest));
    }
  }
}
BENCHMARK(BM_DumpFrames)->Iterations(1);

void BM_FastTexturelessFeatures(benchmark::State& state) {
  const Scenario sc = LoadPresetOrDie("fast-textureless");
  const World world = BuildWorld(sc).value();
  const RobotMotion motion = RobotMotion::Plan(sc);
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  CameraSettings sharp = sc.camera;
  sharp.exposure_s = 0.0;
  auto blur_cam = MakeCamera(sc.camera, world), sharp_cam = MakeCamera(sharp, world);
  const CameraInfo k = MakeCameraInfo(sc.camera);
  const Pose3 mount = CameraMount(sc.camera);
  enum { kTurn, kTextured, kPlain };
  std::vector<int> counts[2][3], strong[2][3];
  for (auto _ : state) {
    const int frames = static_cast<int>(sc.settings.duration_s * sc.camera.rate_hz);
    for (int i = 0; i < frames; i += 3) {
      const double t = i / sc.camera.rate_hz;
      const MotionState st = motion.StateAt(t);
      const int cls = std::fabs(st.omega_rps) > 0.3                                              ? kTurn
                      : SeesTexture(world.walls(), Pose3::FromPose2(st.T_world_base) * mount, k) ? kTextured
                                                                                                 : kPlain;
      const BaseVelocity vel{st.v_mps, st.omega_rps};
      for (int b = 0; b < 2; ++b) {
        CameraSim& cam = b == 0 ? *sharp_cam : *blur_cam;
        const Corners c = CornersWithDepth(cam.Capture(SecondsToStamp(t), st.T_world_base, {}, vel).value());
        counts[b][cls].push_back(c.with_depth);
        strong[b][cls].push_back(c.above_noise);
      }
    }
  }
  for (int b = 0; b < 2; ++b) {
    std::printf("GFTT corners with valid depth per frame, %s:\n", b == 0 ? "no blur" : "blur (preset exposure)");
    Report("turns", counts[b][kTurn]);
    Report("straight, textured", counts[b][kTextured]);
    Report("straight, plain", counts[b][kPlain]);
    std::printf(" of those above the noise (min eigenvalue >= %g):\n", static_cast<double>(kMinEigenAbsolute));
    Report("turns", strong[b][kTurn]);
    Report("straight, textured", strong[b][kTextured]);
    Report("straight, plain", strong[b][kPlain]);
  }
  state.counters["turn_p50_blur"] = Percentile(counts[1][kTurn], 0.5);
  state.counters["turn_p50_sharp"] = Percentile(counts[0][kTurn], 0.5);
  state.counters["textured_p50_blur"] = Percentile(counts[1][kTextured], 0.5);
  state.counters["plain_p50_blur"] = Percentile(counts[1][kPlain], 0.5);
}

BENCHMARK(BM_FinishEffects)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_FastTexturelessRun)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_FastTexturelessFeatures)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
