// Speed of the VACF paper's camera nodes (Kang & Lee, Sec. 3.2-3.3):
//  - BM_FlowDirection: Algorithm 1 (engine/vision/optical_flow.h) per
//    640 x 480 frame of the dynamic-corridor preset's camera (people walking,
//    the robot driving ahead at 30 Hz: the 3 s of the first 15 s with the
//    most people in view; target <= 2 ms). Arg 0: the defaults, 1: without
//    the forward-backward check, 2: a 15 px window. Counter "forward":
//    the share of frames classified forward.
//  - BM_Hog: HogPeopleDetector::Detect per frame: 640 x 480 corridor frames
//    at upscale 0.75 (the default) and 1.0, and OpenCV's vtest.avi frames
//    (768 x 576) at upscale 1.5 (as tests/vision/hog_vtest_test.cpp; skipped
//    without opencv-doc). Counter "people": detections per frame, and for
//    the corridor "truth": the simulator's visible people per frame.
//  - BM_CounterWithFlow: what a VACF step costs the caller per 30 Hz frame:
//    the flow direction plus PeopleCounter at 5 Hz (HOG, defaults), with the
//    detector on the worker thread (1) or inline (0).
// OpenCV runs on one thread (cv::setNumThreads(1)), as one core of the
// pipeline would.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/sim/simulator.h"
#include "engine/vision/optical_flow.h"
#include "engine/vision/people_detector.h"

namespace locstudio {
namespace {

struct Frames {
  std::vector<std::shared_ptr<const Image>> rgb, depth;
  std::vector<Timestamp> stamps;
  std::vector<int> visible;
  CameraInfo camera;
};

const Frames& CorridorFrames() {
  static const Frames frames = [] {
    const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
    const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_VISION_BENCH_SOURCE_DIR;
    auto sc = LoadScenarioFile((root / "projects" / "dynamic-corridor" / "scenario.yaml").string());
    if (!sc.ok()) {
      std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
      std::exit(1);
    }
    sc->settings.duration_s = 15.0;
    auto sim = Simulate(*sc);
    if (!sim.ok()) {
      std::fprintf(stderr, "%s\n", sim.status().ToString().c_str());
      std::exit(1);
    }
    // The 3 s (90 frames) of the 15 s with the most people in view.
    std::vector<int> visible;
    for (const auto& t : sim->camera_truth) visible.push_back(t.visible_people);
    const std::size_t window = std::min<std::size_t>(90, visible.size());
    std::size_t best = 0;
    int best_sum = -1;
    for (std::size_t start = 0; start + window <= visible.size(); start += 15) {
      int sum = 0;
      for (std::size_t k = start; k < start + window; ++k) sum += visible[k];
      if (sum > best_sum) best = start, best_sum = sum;
    }
    Frames f;
    f.camera = sim->log.camera;
    std::size_t k = 0;
    sim->log.ForEach<RgbdFrame>([&](const RgbdFrame& frame) {
      if (k >= best && k < best + window) {
        f.rgb.push_back(*frame.Rgb());
        f.depth.push_back(*frame.Depth());
        f.stamps.push_back(frame.stamp);
        f.visible.push_back(visible[k]);
      }
      ++k;
    });
    std::fprintf(stderr, "dynamic-corridor frames %zu-%zu: %.2f people in view a frame\n", best, best + window,
                 static_cast<double>(best_sum) / static_cast<double>(window));
    return f;
  }();
  return frames;
}

constexpr const char* kVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

// Every 25th frame of vtest.avi as RGB; empty without the video.
const std::vector<Image>& VtestFrames() {
  static const std::vector<Image> frames = [] {
    std::vector<Image> out;
    cv::VideoCapture video(kVideo);
    cv::Mat bgr, rgb;
    for (int i = 0; video.isOpened() && video.read(bgr); ++i) {
      if (i % 25 != 0) continue;
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      Image image;
      image.width = rgb.cols;
      image.height = rgb.rows;
      image.channels = 3;
      image.data.assign(rgb.data, rgb.data + rgb.total() * 3);
      out.push_back(std::move(image));
    }
    return out;
  }();
  return frames;
}

void BM_FlowDirection(benchmark::State& state) {
  cv::setNumThreads(1);
  const Frames& f = CorridorFrames();
  OpticalFlowConfig config;                                 // Arg 0: the defaults
  if (state.range(0) == 1) config.max_back_error_px = 0.0;  // no forward-backward check
  if (state.range(0) == 2) config.window_px = 15;           // a wider Lucas-Kanade window
  OpticalFlowDirection flow(config, f.camera);
  std::size_t i = 0;
  std::int64_t forward = 0, classified = 0;
  for (auto _ : state) {
    if (i == f.rgb.size()) {
      flow.Reset();
      i = 0;
    }
    auto r = flow.Process(f.stamps[i], *f.rgb[i], f.depth[i].get());
    if (r.ok() && r->valid) {
      ++classified;
      forward += r->direction == FlowDirection::kForward ? 1 : 0;
    }
    ++i;
    benchmark::DoNotOptimize(r);
  }
  state.counters["forward"] = classified > 0 ? static_cast<double>(forward) / static_cast<double>(classified) : 0.0;
}
BENCHMARK(BM_FlowDirection)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// Arg: 0 corridor at upscale 0.75, 1 corridor at 1.0, 2 vtest at 1.5.
void BM_Hog(benchmark::State& state) {
  cv::setNumThreads(1);
  const int which = static_cast<int>(state.range(0));
  std::vector<const Image*> images;
  std::vector<int> truth;
  if (which < 2) {
    const Frames& f = CorridorFrames();
    for (std::size_t i = 0; i < f.rgb.size(); i += 10) {
      images.push_back(f.rgb[i].get());
      truth.push_back(f.visible[i]);
    }
  } else {
    for (const Image& image : VtestFrames()) images.push_back(&image);
    if (images.empty()) return state.SkipWithError((std::string("not found: ") + kVideo).c_str());
  }
  HogPeopleConfig config;
  config.upscale = which == 0 ? 0.75 : which == 1 ? 1.0 : 1.5;
  const HogPeopleDetector hog(config);
  std::size_t i = 0;
  std::int64_t people = 0, visible = 0, frames = 0;
  for (auto _ : state) {
    if (i == images.size()) i = 0;
    auto boxes = hog.Detect(*images[i]);
    if (boxes.ok()) people += static_cast<std::int64_t>(boxes->size());
    if (!truth.empty()) visible += truth[i];
    ++frames;
    ++i;
    benchmark::DoNotOptimize(boxes);
  }
  state.counters["people"] = static_cast<double>(people) / static_cast<double>(frames);
  if (!truth.empty()) state.counters["truth"] = static_cast<double>(visible) / static_cast<double>(frames);
  const char* labels[] = {"corridor 640x480 upscale 0.75", "corridor 640x480 upscale 1.0", "vtest 768x576 upscale 1.5"};
  state.SetLabel(labels[which]);
}
BENCHMARK(BM_Hog)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// Arg: 1 worker thread, 0 inline.
void BM_CounterWithFlow(benchmark::State& state) {
  cv::setNumThreads(1);
  const Frames& f = CorridorFrames();
  PeopleCounterConfig config;
  config.rate_hz = 5.0;
  config.worker = state.range(0) == 1;
  OpticalFlowDirection flow(OpticalFlowConfig{}, f.camera);
  auto counter = std::make_unique<PeopleCounter>(config, std::vector<int>{}, 1);
  if (!counter->Reset().ok()) return state.SkipWithError("counter reset");
  std::size_t i = 0;
  // The log replays in a loop with the stamps moving on, so the schedule never restarts.
  Timestamp offset = 0;
  for (auto _ : state) {
    if (i == f.rgb.size()) {
      offset += f.stamps.back() - f.stamps.front() + (f.stamps[1] - f.stamps[0]);
      flow.Reset();
      i = 0;
    }
    auto direction = flow.Process(f.stamps[i] + offset, *f.rgb[i], f.depth[i].get());
    auto count = counter->Process(f.stamps[i] + offset, i, *f.rgb[i]);
    ++i;
    benchmark::DoNotOptimize(direction);
    benchmark::DoNotOptimize(count);
  }
  state.counters["detector_ms_a_frame"] =
      1e3 * counter->DetectorSeconds() / static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
  state.SetLabel(config.worker ? "worker" : "inline");
}
BENCHMARK(BM_CounterWithFlow)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
