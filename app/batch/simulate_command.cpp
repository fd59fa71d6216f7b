// locstudio-batch simulate: a scenario's sensor data as a dataset folder.

#include <CLI/CLI.hpp>

#include <array>
#include <cstdio>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/core/config_io.h"
#include "engine/io/map_server.h"
#include "engine/io/native_dataset.h"
#include "engine/io/native_dataset_stream_writer.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"

namespace locstudio::batch {

namespace {

struct SimulateArgs {
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> sets;
  int seed = -1;
  int png_compression = 0;
};

// What the summary line says of the events written.
struct EventTally {
  std::array<std::size_t, kSensorKindCount> counts{};
  std::size_t total = 0;
  Timestamp first = 0, last = 0;
  void Add(const SensorEvent& event) {
    const Timestamp stamp = StampOf(event);
    if (total++ == 0) first = stamp;
    last = stamp;
    ++counts[static_cast<std::size_t>(KindOf(event))];
  }
};

int RunSimulate(const SimulateArgs& a) {
  auto scenario = LoadScenarioFile(a.scenario_path);
  if (!scenario.ok()) return Fail(scenario.status());
  std::vector<ConfigView> views = scenario->Views();
  for (const auto& set : a.sets) {
    if (Status s = ApplyOverride(set, views); !s.ok()) return Fail(s);
  }
  if (a.seed >= 0) scenario->settings.seed = a.seed;
  if (Status s = scenario->Validate(); !s.ok()) return Fail(s);
  OccupancyGrid map;
  if (!scenario->world.map.empty()) {
    auto grid = ReadMapServerMap(scenario->world.map);
    if (!grid.ok()) return Fail(grid.status());
    map = std::move(*grid);
  }
  // The RGB-D camera renders with OpenGL: an OSMesa context of our own, current on this thread.
  std::unique_ptr<OffscreenContext> gl_context;
  GlGetProcFn get_proc;
  if (scenario->camera.enabled) {
    auto ctx = OffscreenContext::Create(1, 1);
    if (!ctx.ok()) {
      return Fail(Status(ctx.status().code(), "camera: " + ctx.status().message() +
                                                  "; run with --set camera.enabled=false to simulate without it"));
    }
    gl_context = std::move(*ctx);
    if (Status s = gl_context->MakeCurrent(); !s.ok()) return Fail(s);
    get_proc = OffscreenContext::GetProcFn();
  }
  // Each event goes into the dataset's staging folder as it is simulated
  // (camera images encoded and written on workers); nothing in the dataset
  // folder changes before Finish publishes it.
  NativeDatasetWriteOptions write_options;
  write_options.png_compression = a.png_compression;
  auto writer = NativeDatasetStreamWriter::Open(a.out_dir, write_options);
  if (!writer.ok()) return Fail(writer.status());
  EventTally tally;
  const SensorEventSink sink = [&](SensorEvent&& event) {
    tally.Add(event);
    return (*writer)->Add(event);
  };
  ProgressBar bar("simulating");
  auto result = SimulateToSink(*scenario, sink, scenario->world.map.empty() ? nullptr : &map, bar.Callback(), nullptr,
                               gl_context ? &get_proc : nullptr);
  bar.Finish();
  if (!result.ok()) return Fail(result.status());
  ProgressBar writing("writing");
  if (Status s = (*writer)->Finish(result->log, writing.Callback()); !s.ok()) return Fail(s);
  writing.Finish();
  const auto count = [&](SensorKind k) { return tally.counts[static_cast<std::size_t>(k)]; };
  std::printf(
      "wrote %s: %.1f s, %zu laser scans, %zu odometry, %zu imu, %zu rgb-d frames, %zu ground-truth poses, "
      "%zu people, %zu kidnaps\n",
      a.out_dir.c_str(), StampToSeconds(tally.last - tally.first), count(SensorKind::kLaserScan),
      count(SensorKind::kOdometry), count(SensorKind::kImu), count(SensorKind::kRgbd), count(SensorKind::kGroundTruth),
      result->people.size(), result->kidnaps.size());
  return kExitOk;
}

}  // namespace

void RegisterSimulate(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a scenario (2-D LiDAR, wheel odometry, IMU, RGB-D camera, people, kidnaps; exact ground "
      "truth) and "
      "write a locstudio dataset folder. Presets are in projects/*/scenario.yaml.");
  cmd->add_option("scenario", args->scenario_path, "scenario YAML")->required();
  cmd->add_option("--out", args->out_dir, "output dataset folder")->required();
  cmd->add_option("--seed", args->seed, "random seed 0..2147483647 (overrides the scenario's scenario.seed)")
      ->check(CLI::Range(0, 2147483647));
  cmd->add_option("--set", args->sets, "override a parameter, e.g. --set lidar.range_sigma=0.02");
  cmd->add_option("--png-compression", args->png_compression,
                  "zlib level of the camera images: 0 = stored (fastest, default) .. 9")
      ->check(CLI::Range(0, 9));
  cmd->callback([args, exit_code] { *exit_code = RunSimulate(*args); });
}

}  // namespace locstudio::batch
