// Speed of the simulator with its RGB-D camera. The headline numbers are the
// dynamic-corridor preset over 60 s (LiDAR 10 Hz, odometry and IMU 100 Hz,
// RGB-D 30 Hz at 640 x 480, 14 people): in memory, and with the native
// dataset (CSV + PNG images) written to disk: ToDisk streams the images to
// disk while the simulation runs (NativeDatasetFrameWriter as the
// simulator's frame sink), ToDiskAfterwards writes the whole log once
// simulated (WriteNativeDataset). The argument is the PNG level (0 stored,
// 1 literal-only Huffman, native_dataset_png.h). Counter "sim_s_per_s" is
// simulated seconds per wall second (the real-time factor); the target is
// >= 3. On a shared machine read the load line of the output with it: the
// run is CPU-bound (~30 s of CPU for the 60 s, rendering included).

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/io/image_io.h"
#include "engine/io/native_dataset_png.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_frame_writer.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

std::string PresetPath(const std::string& name) {
  const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
  const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_SIM_BENCH_SOURCE_DIR;
  return (root / "projects" / name / "scenario.yaml").string();
}

Scenario LoadOrDie(const std::string& name, double duration_s) {
  auto sc = LoadScenarioFile(PresetPath(name));
  if (!sc.ok()) {
    std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
    std::exit(1);
  }
  sc->settings.duration_s = duration_s;
  return *sc;
}

enum class Output { kMemory, kDiskStreamed, kDiskAfter };

std::uintmax_t FolderBytes(const std::filesystem::path& dir) {
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec)) bytes += e.file_size(ec);
  }
  return bytes;
}

// kDiskStreamed writes the images while the simulation runs (the frame
// writer as the simulator's frame sink), kDiskAfter writes the whole log
// once simulated (WriteNativeDataset).
void RunPreset(benchmark::State& state, const std::string& name, double duration_s, Output output) {
  const Scenario sc = LoadOrDie(name, duration_s);
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "locstudio_sim_camera_bench";
  NativeDatasetWriteOptions options;
  options.png_compression = static_cast<int>(state.range(0));
  std::size_t frames = 0;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    std::unique_ptr<NativeDatasetFrameWriter> writer;
    if (output == Output::kDiskStreamed) writer = NativeDatasetFrameWriter::Open(out.string(), options).value();
    auto r = Simulate(sc, nullptr, {}, nullptr, nullptr, writer ? writer->Sink() : CameraFrameSink{});
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      break;
    }
    Status s = Status::Ok();
    if (writer) s = writer->Finish(r->log);
    if (output == Output::kDiskAfter) s = WriteNativeDataset(out.string(), r->log, options);
    if (!s.ok()) {
      state.SkipWithError(s.ToString().c_str());
      break;
    }
    frames = r->log.Count(SensorKind::kRgbd);
    benchmark::DoNotOptimize(frames);
  }
  if (output != Output::kMemory) bytes = FolderBytes(out);
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
  state.counters["sim_s_per_s"] =
      benchmark::Counter(sc.settings.duration_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_DynamicCorridor60sWithCamera(benchmark::State& state) {
  RunPreset(state, "dynamic-corridor", 60.0, Output::kMemory);
}
void BM_DynamicCorridor60sWithCameraToDisk(benchmark::State& state) {
  RunPreset(state, "dynamic-corridor", 60.0, Output::kDiskStreamed);
}
void BM_DynamicCorridor60sWithCameraToDiskAfterwards(benchmark::State& state) {
  RunPreset(state, "dynamic-corridor", 60.0, Output::kDiskAfter);
}

// The writer alone: one 60 s simulation, written again each iteration at zlib
// level range(0).
void BM_WriteDynamicCorridor60s(benchmark::State& state) {
  const Scenario sc = LoadOrDie("dynamic-corridor", 60.0);
  auto r = Simulate(sc);
  if (!r.ok()) {
    state.SkipWithError(r.status().ToString().c_str());
    return;
  }
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "locstudio_sim_camera_bench_write";
  NativeDatasetWriteOptions options;
  options.png_compression = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const Status s = WriteNativeDataset(out.string(), r->log, options);
    if (!s.ok()) state.SkipWithError(s.ToString().c_str());
  }
  state.counters["bytes"] = static_cast<double>(FolderBytes(out));
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
}

// One frame (render, readback, noise) in the dynamic corridor with its people.
void BM_CameraFrame(benchmark::State& state) {
  const Scenario sc = LoadOrDie("dynamic-corridor", 60.0);
  const World world = BuildWorld(sc).value();
  auto tracks = SimulatePeople(sc.people, world, 60.0, sc.settings.people_step_s, 1).value();
  std::vector<CameraPerson> people;
  for (const auto& p : tracks) people.push_back({p.PositionAt(30.0), p.radius_m, 1.7, p.id});
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  auto cam = CameraSim::Create(sc.camera, world, "textured", 1, 2, OffscreenContext::GetProcFn()).value();
  const Pose2 pose = RobotMotion::Plan(sc).PoseAt(30.0);
  for (auto _ : state) {
    auto frame = cam->Capture(0, pose, people);
    benchmark::DoNotOptimize(frame);
  }
}

// The renderer alone (draw + glReadPixels + unpacking), no noise, buffers reused.
void BM_CameraRenderOnly(benchmark::State& state) {
  const Scenario sc = LoadOrDie("dynamic-corridor", 60.0);
  const World world = BuildWorld(sc).value();
  std::vector<MeshWall> walls;
  for (const auto& w : world.walls()) walls.push_back({w.a, w.b, WallLook::kTextured});
  const WorldMesh mesh = WorldMesh::FromWalls(walls, {}).value();
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  auto renderer = CameraRenderer::Create(OffscreenContext::GetProcFn(), mesh, PinholeIntrinsics{}).value();
  const Pose3 pose = Pose3::FromPose2(RobotMotion::Plan(sc).PoseAt(30.0)) * CameraMount(sc.camera);
  Image rgb, depth;
  for (auto _ : state) {
    if (!renderer->Render(pose, {}, &rgb, &depth).ok()) state.SkipWithError("render failed");
  }
}

// PNG encoding of one noisy frame (colour and depth), as the dataset writer does.
void BM_EncodeFramePng(benchmark::State& state) {
  const Scenario sc = LoadOrDie("dynamic-corridor", 60.0);
  const World world = BuildWorld(sc).value();
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  auto cam = CameraSim::Create(sc.camera, world, "textured", 1, 2, OffscreenContext::GetProcFn()).value();
  const RgbdFrame frame = cam->Capture(0, RobotMotion::Plan(sc).PoseAt(30.0), {}).value();
  const std::string dir = std::filesystem::temp_directory_path().string();
  for (auto _ : state) {
    if (!WritePng(dir + "/locstudio_bench_rgb.png", **frame.Rgb()).ok() ||
        !WritePng(dir + "/locstudio_bench_depth.png", **frame.Depth()).ok()) {
      state.SkipWithError("png failed");
    }
  }
  state.counters["rgb_bytes_opencv"] =
      static_cast<double>(std::filesystem::file_size(dir + "/locstudio_bench_rgb.png"));
  state.counters["depth_bytes_opencv"] =
      static_cast<double>(std::filesystem::file_size(dir + "/locstudio_bench_depth.png"));
}

// The native dataset writer's encoder on the same frame (in memory only).
void BM_EncodeFramePngFast(benchmark::State& state) {
  const Scenario sc = LoadOrDie("dynamic-corridor", 60.0);
  const World world = BuildWorld(sc).value();
  auto ctx = OffscreenContext::Create(1, 1).value();
  if (!ctx->MakeCurrent().ok()) state.SkipWithError("no GL context");
  auto cam = CameraSim::Create(sc.camera, world, "textured", 1, 2, OffscreenContext::GetProcFn()).value();
  const RgbdFrame frame = cam->Capture(0, RobotMotion::Plan(sc).PoseAt(30.0), {}).value();
  std::size_t rgb = 0, depth = 0;
  std::string png;
  for (auto _ : state) {
    if (!EncodePngFast(**frame.Rgb(), static_cast<int>(state.range(0)), &png).ok()) state.SkipWithError("png failed");
    rgb = png.size();
    if (!EncodePngFast(**frame.Depth(), static_cast<int>(state.range(0)), &png).ok()) state.SkipWithError("png failed");
    depth = png.size();
  }
  state.counters["rgb_bytes"] = static_cast<double>(rgb);
  state.counters["depth_bytes"] = static_cast<double>(depth);
}

BENCHMARK(BM_EncodeFramePngFast)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_EncodeFramePng)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_CameraRenderOnly)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
// Arg: zlib level of the PNGs (0 = stored, the writer's default).
BENCHMARK(BM_DynamicCorridor60sWithCamera)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_DynamicCorridor60sWithCameraToDisk)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_DynamicCorridor60sWithCameraToDiskAfterwards)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_WriteDynamicCorridor60s)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(2);
BENCHMARK(BM_CameraFrame)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
