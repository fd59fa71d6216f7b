// locstudio-batch render: a map, or a project's map with its runs, as a PNG
// (engine/render through OSMesa; no display needed).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/output.h"
#include "app/batch/progress_bar.h"
#include "engine/core/parse.h"
#include "engine/io/format.h"
#include "engine/io/image_io.h"
#include "engine/io/map_server.h"
#include "engine/render/render_to_image.h"
#include "engine/report/map_scene.h"
#include "maps/lsmap_file.h"

namespace locstudio::batch {

namespace {

struct RenderArgs {
  std::string input;
  std::string out;
  std::string size = "1280x960";
  std::string layers = "grid,trajectories,gt_points,keyframes";
  std::string view = "2d";
  std::string title;
  double time_s = -1.0;
};

Expected<std::pair<int, int>> ParseSize(const std::string& text) {
  const auto f = SplitFields(text, 'x');
  if (f.size() == 2) {
    const auto w = ParseInt(f[0]), h = ParseInt(f[1]);
    if (w && h && *w >= 16 && *h >= 16 && *w <= 16384 && *h <= 16384) {
      return std::make_pair(static_cast<int>(*w), static_cast<int>(*h));
    }
  }
  return InvalidArgument("--size: expected WxH with 16..16384 pixels a side, got '" + text + "'");
}

bool EndsWithPng(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".png" || ext == ".PNG";
}

int RunRender(const RenderArgs& a, const std::shared_ptr<const LocalizerRegistry>& registry) {
  if (!EndsWithPng(a.out)) {
    return Fail(InvalidArgument("--out: render writes PNG images; name the file .png, got '" + a.out + "'"));
  }
  if (!std::isfinite(a.time_s) || (a.time_s < 0.0 && a.time_s != -1.0)) {
    return Fail(InvalidArgument("--time: expected seconds >= 0 from the log's start, got " + std::to_string(a.time_s)));
  }
  auto size = ParseSize(a.size);
  if (!size.ok()) return Fail(size.status());
  auto layers = MapLayers::Parse(a.layers);
  if (!layers.ok()) return Fail(layers.status());
  if (a.view != "2d" && a.view != "3d") return Fail(InvalidArgument("--view: expected 2d or 3d, got '" + a.view + "'"));
  const RenderScene::ViewMode view = a.view == "3d" ? RenderScene::ViewMode::k3D : RenderScene::ViewMode::k2D;

  Expected<Image> image = InvalidArgument("nothing rendered");
  const FileFormat format = DetectFileFormat(a.input);
  if (format == FileFormat::kLsmap) {
    // A hybrid map: its localization grid, its keyframes and GT points.
    auto map = ReadLsmap(a.input);
    if (!map.ok()) return Fail(map.status());
    RenderScene scene;
    if (layers->grid) scene.grid = map->Grid(kLocalizationGrid);
    if (layers->keyframes) scene.keyframes = KeyframeGlyphs(*map);
    if (layers->gt_points) {
      for (const GroundTruthPoint& p : map->annotations.gt_points) {
        scene.gt_points.push_back({p.name, Eigen::Vector2d(p.x_m, p.y_m),
                                   p.has_yaw ? std::optional<double>(p.yaw_rad) : std::nullopt, std::nullopt});
      }
    }
    scene.title = a.title;
    scene.view = view;
    scene.fit_view = true;
    image = RenderToImage(scene, size->first, size->second);
  } else if (format == FileFormat::kMapServerYaml) {
    // A bare map: the grid only.
    auto grid = ReadMapServerMap(a.input);
    if (!grid.ok()) return Fail(grid.status());
    RenderScene scene;
    scene.grid = &*grid;
    scene.title = a.title;
    scene.view = view;
    scene.fit_view = true;
    image = RenderToImage(scene, size->first, size->second);
  } else {
    auto project = Project::Load(a.input, *registry);
    if (!project.ok()) return Fail(project.status());
    ProgressBar bar("render");
    auto session = Session::Open(std::move(*project), registry, {.stream_log = true}, bar.Callback());
    if (!session.ok()) return Fail(session.status());
    // Trajectories, particles and the scan at the estimate need the runs.
    std::vector<std::shared_ptr<const PipelineRun>> kept;
    std::vector<const PipelineRun*> runs;
    if (layers->trajectories || layers->particles) {
      for (std::size_t i = 0; i < (*session)->project().pipelines.size(); ++i) {
        auto run = (*session)->RunPipeline(i, bar.Callback());
        if (!run.ok()) return Fail(run.status());
        kept.push_back(*run);
        runs.push_back(run->get());
      }
    }
    bar.Finish();
    MapSceneOptions o;
    o.layers = *layers;
    o.title = a.title.empty() ? (*session)->project().name : a.title;
    o.view = view;
    if (a.time_s >= 0) o.time_s = a.time_s;
    image = RenderMapImage(**session, runs, o, size->first, size->second);
  }
  if (!image.ok()) return Fail(image.status());
  if (Status s = WritePng(a.out, *image); !s.ok()) return Fail(s);
  std::printf("wrote %s (%d x %d)\n", a.out.c_str(), image->width, image->height);
  return kExitOk;
}

}  // namespace

void RegisterRender(CLI::App& app, const BatchContext& context, int* exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a map (map_server YAML), a hybrid map (.lsmap: its grid, its keyframes as camera glyphs at their "
      "poses, its GT points) or a project (its map, ground truth, ground-truth points, an .lsmap map's keyframes "
      "and, for the trajectories and particles layers, every pipeline's run) to a PNG, offscreen.");
  cmd->add_option("input", args->input, "map_server YAML, MAP.lsmap or project.yaml")->required();
  cmd->add_option("--out", args->out, "output PNG (the name must end in .png)")->required();
  cmd->add_option("--size", args->size, "image size WxH in pixels")->capture_default_str();
  cmd->add_option("--layers", args->layers,
                  "comma list of grid, trajectories, gt_points, particles, scan, people, keyframes")
      ->capture_default_str();
  cmd->add_option("--view", args->view, "2d (top-down) or 3d (orbit)")->capture_default_str();
  cmd->add_option("--time", args->time_s,
                  "seconds from the log's start for particles, scan and people (default: the end)");
  cmd->add_option("--title", args->title, "title drawn on the image (default: the project name)");
  cmd->callback([args, registry = context.registry, exit_code] { *exit_code = RunRender(*args, registry); });
}

}  // namespace locstudio::batch
