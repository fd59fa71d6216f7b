// Speed of RGB-D visual odometry per 640 x 480 frame: ours (RgbdVo,
// engine/vision/rgbd_vo.h, GFTT/BRIEF + RANSAC PnP against the local map;
// and with ORB detection) and OpenCV contrib's dense cv::rgbd odometry
// beside it (rgbd, icp, rgbd_icp). Frames: 3 s of the static-corridor
// preset's camera at 30 Hz (the simulator's noise on), replayed in order;
// at the end of the frames each tracker restarts. OpenCV runs on one
// thread (cv::setNumThreads(1)): the target for ours is <= 10 ms a frame
// on one core. Counter "tracked" is the share of frames tracked.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/sim/camera_sim.h"
#include "engine/sim/simulator.h"
#include "engine/vision/rgbd_vo.h"
#include "engine/vision/rgbd_vo_opencv.h"

namespace locstudio {
namespace {

struct Frames {
  std::vector<std::shared_ptr<const Image>> rgb, depth;
  CameraInfo camera;
  Pose3 T_base_camera;
  Pose3 start;  // T_world_camera of the first frame
};

const Frames& CorridorFrames() {
  static const Frames frames = [] {
    const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
    const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_VO_BENCH_SOURCE_DIR;
    auto sc = LoadScenarioFile((root / "projects" / "static-corridor" / "scenario.yaml").string());
    if (!sc.ok()) {
      std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
      std::exit(1);
    }
    sc->settings.duration_s = 3.0;
    auto sim = Simulate(*sc);
    if (!sim.ok()) {
      std::fprintf(stderr, "%s\n", sim.status().ToString().c_str());
      std::exit(1);
    }
    Frames f;
    f.camera = sim->log.camera;
    f.T_base_camera = *sim->log.ExtrinsicsOf("camera", "camera");
    sim->log.ForEach<RgbdFrame>([&](const RgbdFrame& frame) {
      f.rgb.push_back(*frame.Rgb());
      f.depth.push_back(*frame.Depth());
    });
    return f;
  }();
  return frames;
}

template <typename Tracker>
void Replay(benchmark::State& state, Tracker& tracker, const Frames& f) {
  cv::setNumThreads(1);
  std::size_t i = 0;
  std::int64_t tracked = 0, frames = 0;
  tracker.Reset(f.start);
  for (auto _ : state) {
    if (i == f.rgb.size()) {
      state.PauseTiming();
      tracker.Reset(f.start);
      i = 0;
      state.ResumeTiming();
    }
    auto r = tracker.Track(*f.rgb[i], *f.depth[i]);
    if (r.ok() && r->outcome == VoFrameResult::Outcome::kTracked) ++tracked;
    ++frames;
    ++i;
    benchmark::DoNotOptimize(r);
  }
  state.counters["tracked"] = frames > 0 ? static_cast<double>(tracked) / static_cast<double>(frames) : 0.0;
}

void BM_Vo(benchmark::State& state) {
  const Frames& f = CorridorFrames();
  RgbdVoConfig config;
  config.detector = state.range(0) == 0 ? VoDetector::kGftt : VoDetector::kOrb;
  auto vo = RgbdVo::Create(config, f.camera);
  if (!vo.ok()) return state.SkipWithError(vo.status().ToString().c_str());
  Replay(state, **vo, f);
  state.SetLabel(state.range(0) == 0 ? "ours gftt/brief" : "ours orb");
}
BENCHMARK(BM_Vo)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_OpenCvRgbd(benchmark::State& state) {
  const Frames& f = CorridorFrames();
  OpenCvRgbdOdometryConfig config;
  const char* names[] = {"opencv rgbd", "opencv icp", "opencv rgbd_icp"};
  config.method = static_cast<OpenCvOdometryMethod>(state.range(0));
  auto odometry = OpenCvRgbdOdometry::Create(config, f.camera);
  if (!odometry.ok()) return state.SkipWithError(odometry.status().ToString().c_str());
  Replay(state, **odometry, f);
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_OpenCvRgbd)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
