// The studio's tuning loop on the dynamic-corridor example project (the
// simulated 60 s corridor, 600 scans). Target: <= 1 s wall time from a
// parameter change to its metrics.
//
//  * BM_TuningLoop_*: without the widgets — a parameter change -> the
//    selected LiDAR pipelines re-run over the whole log (in parallel, one
//    worker each, as RunManager does) -> metrics (ATE, RMSE at GT points).
//  * BM_Window_*: the real main window (StudioWindow): opening the project
//    (the largest event-loop gap while it opens and runs, CPU and wall, as
//    counters — the GUI tests only bound it with a wide margin), and a
//    parameter change in the panel -> the new row's metrics in the runs
//    table, including the panel's 300 ms debounce. That benchmark fails
//    (SkipWithError) when a pipeline whose inputs did not change re-runs.
//
// The window needs a QApplication: run under xvfb-run, or without a
// display on the offscreen platform (the map view then draws through
// OSMesa), which main() picks when DISPLAY is unset.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <QApplication>
#include <QElapsedTimer>
#include <QStandardPaths>
#include <QSurfaceFormat>

#include "app/gui/studio_window.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/mask.h"
#include "tests/studio/event_loop_watch.h"
#include "tests/testing/test_data.h"
#include "widgets/studio/parameter_panel.h"
#include "widgets/studio/run_job.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"
#include "widgets/studio/workspace.h"

namespace locstudio {
namespace {

const Workspace& Project() {
  static const Workspace ws = [] {
    auto opened = OpenWorkspace(std::string(LOCSTUDIO_BENCH_SOURCE_DIR) + "/projects/dynamic-corridor",
                                std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry()));
    if (!opened.ok()) {
      std::fprintf(stderr, "%s\n", opened.status().message().c_str());
      std::abort();
    }
    Workspace w = std::move(*opened);
    // Eight GT points along the ground truth, as a user would place them.
    for (int i = 1; i <= 8; ++i) {
      const auto& p = w.ground_truth()[w.ground_truth().size() * static_cast<std::size_t>(i) / 9];
      w.gt_points.push_back({"P" + std::to_string(i), p.stamp, p.pose.translation().x(), p.pose.translation().y(),
                             p.pose.ToPose2().yaw(), true});
    }
    return w;
  }();
  return ws;
}

RunRequest Request(const std::string& pipeline, std::vector<std::string> assignments) {
  const Workspace& ws = Project();
  static const auto map = std::make_shared<const OccupancyGrid>(MaskedMap(ws.map, ws.mask));
  RunRequest r;
  r.session = ws.session;
  r.spec = ws.pipelines()[static_cast<std::size_t>(ws.session->project().FindPipeline(pipeline))];
  for (const std::string& a : assignments) {
    const auto setting = ParseAssignment(a);
    if (setting.ok()) r.spec.Set(setting->section, setting->key, setting->value);
  }
  r.assignments = std::move(assignments);
  r.map = map;
  r.gt_points = ws.gt_points;
  return r;
}

// One loop: the changed value is alternated so every iteration is a real change.
void RunLoop(benchmark::State& state, const std::vector<std::string>& pipelines, const std::string& key,
             const std::vector<std::string>& values) {
  Project();
  std::size_t k = 0;
  double ate = 0.0;
  for (auto _ : state) {
    const std::string value = values[k++ % values.size()];
    std::vector<Expected<RunRecord>> results(pipelines.size(), InvalidArgument("not run"));
    std::vector<std::thread> workers;
    for (std::size_t i = 0; i < pipelines.size(); ++i) {
      std::vector<std::string> a;
      if (key.rfind(pipelines[i] + ".", 0) == 0) a.push_back(key + "=" + value);
      workers.emplace_back([&, i, a] { results[i] = ExecuteRun(Request(pipelines[i], a), {}, {}); });
    }
    for (auto& w : workers) w.join();
    for (auto& r : results) {
      if (!r.ok()) {
        state.SkipWithError(r.status().message().c_str());
        return;
      }
      ate = r->metrics.ate_rmse_m;
    }
    benchmark::DoNotOptimize(ate);
  }
  state.counters["last_ate_m"] = ate;
}

void BM_TuningLoop_AmclAndLidarOdom(benchmark::State& state) {
  RunLoop(state, {"amcl", "lidar_odom"}, "amcl.laser_likelihood_max_dist", {"1.5", "2.0"});
}
void BM_TuningLoop_Amcl(benchmark::State& state) {
  RunLoop(state, {"amcl"}, "amcl.laser_likelihood_max_dist", {"1.5", "2.0"});
}
void BM_TuningLoop_Mcl(benchmark::State& state) { RunLoop(state, {"mcl"}, "mcl.particles", {"400", "500"}); }
void BM_TuningLoop_Emcl2(benchmark::State& state) { RunLoop(state, {"emcl2"}, "emcl2.num_particles", {"400", "500"}); }
void BM_TuningLoop_LidarOdom(benchmark::State& state) {
  RunLoop(state, {"lidar_odom"}, "lidar_odom.min_score", {"0.3", "0.35"});
}

BENCHMARK(BM_TuningLoop_AmclAndLidarOdom)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(7);
BENCHMARK(BM_TuningLoop_Amcl)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);
BENCHMARK(BM_TuningLoop_LidarOdom)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);
BENCHMARK(BM_TuningLoop_Mcl)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);
BENCHMARK(BM_TuningLoop_Emcl2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);

// The main window on a copy of the project, opened on first use.
struct Window {
  testing::TempDir tmp;
  StudioWindow* window = nullptr;
  double open_s = 0.0, open_gap_cpu_ms = 0.0, open_gap_wall_ms = 0.0;
  std::string error;
};

Window& OpenWindow() {
  static Window* w = [] {
    auto* out = new Window;
    namespace fs = std::filesystem;
    fs::copy(fs::path(LOCSTUDIO_BENCH_SOURCE_DIR) / "projects/dynamic-corridor", out->tmp.path() / "dynamic-corridor");
    out->window = new StudioWindow(QString::fromStdString(out->tmp.File("recovery")));
    out->window->show();
    testing::WaitUntil([] { return false; }, 500);  // the first frame (GL context, shaders) is start-up
    bool opened = false;
    QObject::connect(out->window, &StudioWindow::projectOpened, [&opened](bool, const QString&) { opened = true; });
    testing::EventLoopWatch watch;
    watch.Start();
    QElapsedTimer t;
    t.start();
    out->window->openProject(QString::fromStdString(out->tmp.File("dynamic-corridor")));
    const bool ok = testing::WaitUntil([&] { return opened && !out->window->runManager()->isBusy(); }, 300000);
    out->open_s = static_cast<double>(t.elapsed()) * 1e-3;
    out->open_gap_cpu_ms = watch.Stop();
    out->open_gap_wall_ms = watch.max_wall_gap_ms();
    if (!ok || !out->window->hasProject()) out->error = "open failed: " + out->window->lastError().toStdString();
    return out;
  }();
  return *w;
}

void BM_Window_OpenProjectAndRun(benchmark::State& state) {
  Window& w = OpenWindow();
  if (!w.error.empty()) {
    state.SkipWithError(w.error.c_str());
    return;
  }
  for (auto _ : state) state.SetIterationTime(w.open_s);  // measured once: a second open would hit caches
  state.counters["max_gap_cpu_ms"] = w.open_gap_cpu_ms;
  state.counters["max_gap_wall_ms"] = w.open_gap_wall_ms;
  state.counters["runs"] = w.window->runsModel()->rowCount();
}

// A change of `key` in the panel (alternating `values`) until the new row
// of `pipeline` shows its metrics; every other ticked pipeline must not run.
void WindowChange(benchmark::State& state, const std::string& pipeline, const std::string& key,
                  const std::vector<std::string>& values) {
  Window& w = OpenWindow();
  if (!w.error.empty()) {
    state.SkipWithError(w.error.c_str());
    return;
  }
  ParameterPanel* panel = w.window->parameterPanel();
  RunsModel* runs = w.window->runsModel();
  const auto ticked = panel->selectedPipelines();
  if (std::find(ticked.begin(), ticked.end(), pipeline) == ticked.end()) {
    state.SkipWithError((pipeline + " is not ticked in the project").c_str());
    return;
  }
  double max_gap = 0.0;
  for (auto _ : state) {
    const int before = runs->rowCount();
    // A real change every time: the first of `values` the panel does not hold now.
    const QString now = panel->value(pipeline, key);
    std::string value = values.front();
    for (const std::string& v : values) {
      if (QString::fromStdString(v).toDouble() != now.toDouble()) {
        value = v;
        break;
      }
    }
    testing::EventLoopWatch watch;
    watch.Start();
    QElapsedTimer t;
    t.start();
    const QString problem = panel->setValue(pipeline, key, value);
    if (!problem.isEmpty()) {
      state.SkipWithError(problem.toStdString().c_str());
      return;
    }
    const bool done = testing::WaitUntil([&] { return runs->rowCount() > before; }, 120000);
    state.SetIterationTime(static_cast<double>(t.nsecsElapsed()) * 1e-9);
    testing::WaitUntil([&] { return !w.window->runManager()->isBusy(); }, 120000);
    max_gap = std::max(max_gap, watch.Stop());
    if (!done || runs->rowCount() != before + 1 || runs->runAt(before)->pipeline != pipeline) {
      state.SkipWithError(
          ("expected one new row, of " + pipeline + "; got " + std::to_string(runs->rowCount() - before) +
           " (first: " + (runs->rowCount() > before ? runs->runAt(before)->pipeline : std::string("none")) + ")")
              .c_str());
      return;
    }
    if (!runs->runAt(before)->error.empty()) {
      state.SkipWithError(runs->runAt(before)->error.c_str());
      return;
    }
  }
  state.counters["ticked"] = static_cast<double>(ticked.size());
  state.counters["max_gap_cpu_ms"] = max_gap;
  state.counters["last_ate_m"] = runs->runAt(runs->rowCount() - 1)->metrics.ate_rmse_m;
}

void BM_Window_AmclChangeToMetrics(benchmark::State& state) {
  WindowChange(state, "amcl", "amcl.alpha1", {"0.2", "0.3"});
}
void BM_Window_LidarOdomChangeToMetrics(benchmark::State& state) {
  WindowChange(state, "lidar_odom", "lidar_odom.min_score", {"0.3", "0.35"});
}

BENCHMARK(BM_Window_OpenProjectAndRun)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_Window_AmclChangeToMetrics)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1)->Repetitions(7);
BENCHMARK(BM_Window_LidarOdomChangeToMetrics)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(5);

}  // namespace
}  // namespace locstudio

int main(int argc, char** argv) {
  if (std::getenv("DISPLAY") == nullptr && std::getenv("QT_QPA_PLATFORM") == nullptr) {
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
  }
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QStandardPaths::setTestModeEnabled(true);  // the benchmark's settings are not the user's
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("locstudio-bench");
  QCoreApplication::setApplicationName("locstudio-bench");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
