// The studio's map view while panning and zooming: one repaint of the
// QOpenGLWidget (1280 x 800) per step, with the GL work finished, on a
// 4000 x 4000-cell map with 5 trajectories of 10 000 poses. The grid texture
// is uploaded once; a pan or zoom step only redraws. The first repaint (the
// upload) is timed on its own. Needs a display with OpenGL:
//
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/bench/bench_map_view

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QImage>

#include <cmath>
#include <memory>

#include "bench/large_grid.h"
#include "engine/render/scene_builder.h"
#include "widgets/studio/map_view.h"

namespace locstudio {
namespace {

using bench::LargeGrid;

MapView* View() {
  static MapView* view = [] {
    auto* v = new MapView;
    v->resize(1280, 800);
    RenderScene& s = v->scene();
    s.grid = &LargeGrid();
    for (int k = 0; k < 5; ++k) {
      RenderScene::TrajectoryLayer t;
      t.name = "run " + std::to_string(k + 1);
      t.color = PaletteColor(static_cast<std::size_t>(k));
      for (int i = 0; i < 10000; ++i) {
        const double u = 2.0 * M_PI * i / 10000.0;
        t.points.emplace_back(100.0 + (70.0 - 8.0 * k) * std::cos(u) + 3.0 * std::sin(37.0 * u + k),
                              100.0 + (60.0 - 6.0 * k) * std::sin(2.0 * u) + 3.0 * std::cos(23.0 * u + k));
      }
      s.trajectories.push_back(std::move(t));
    }
    v->show();
    v->fitView();
    QApplication::processEvents();
    return v;
  }();
  return view;
}

// Renders the changed view now: grabFramebuffer() runs paintGL for a dirty
// widget and reads the frame back (the read-back of 1280 x 800 pixels is
// included, so this is an upper bound of a frame).
void Frame(MapView* v) {
  v->update();
  const QImage frame = v->grabFramebuffer();
  benchmark::DoNotOptimize(frame.constBits());
}

void BM_MapViewFirstFrame(benchmark::State& state) {
  for (auto _ : state) {
    auto v = std::make_unique<MapView>();
    v->resize(1280, 800);
    v->scene().grid = &LargeGrid();
    v->show();
    v->fitView();
    QApplication::processEvents();
    Frame(v.get());
    if (!v->renderError().isEmpty()) state.SkipWithError(v->renderError().toStdString().c_str());
  }
}

void BM_MapViewPanStep(benchmark::State& state) {
  MapView* v = View();
  Frame(v);
  int k = 0;
  for (auto _ : state) {
    const double a = 0.1 * k++;
    v->scene().view_2d.center += 2.0 * Eigen::Vector2d(std::cos(a), std::sin(a));  // metres per step
    Frame(v);
  }
  if (!v->renderError().isEmpty()) state.SkipWithError(v->renderError().toStdString().c_str());
}

void BM_MapViewZoomStep(benchmark::State& state) {
  MapView* v = View();
  v->fitView();
  Frame(v);
  int k = 0;
  for (auto _ : state) {
    // In to about 1 cm per pixel and back out, about the cursor.
    const double factor = (k++ / 20) % 2 == 0 ? 0.85 : 1.0 / 0.85;
    v->zoomBy(factor, QPointF(700, 380));
    Frame(v);
  }
  if (!v->renderError().isEmpty()) state.SkipWithError(v->renderError().toStdString().c_str());
}

BENCHMARK(BM_MapViewFirstFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_MapViewPanStep)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_MapViewZoomStep)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace locstudio

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
