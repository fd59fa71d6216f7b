#pragma once
// RenderScene: what to draw, as plain data (no GL). The Renderer draws it in
// a top-down 2-D view or an orbiting 3-D view. Pointers are borrowed: the
// caller keeps the grid alive while rendering.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"
#include "engine/plot/palette.h"
#include "engine/render/view.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

struct Rgba {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;
  // Rgba::Hex(0x1f77b4) -> the colour #1f77b4.
  static constexpr Rgba Hex(std::uint32_t rgb, float alpha = 1.0f) {
    return {static_cast<float>((rgb >> 16) & 0xff) / 255.0f, static_cast<float>((rgb >> 8) & 0xff) / 255.0f,
            static_cast<float>(rgb & 0xff) / 255.0f, alpha};
  }
};

// A distinct colour for layer i (the "tab10" palette, cycled); runs take
// theirs from engine/plot/palette.h.
Rgba PaletteColor(std::size_t i);

// The heat ramp of the cell layers (error heat map): t in [0, 1] from pale
// yellow (small) through orange to dark red (large), ColorBrewer's YlOrRd
// stops interpolated linearly; t outside is clamped, NaN gives grey.
Rgba HeatColor(double t, float alpha = 1.0f);

struct RenderScene {
  enum class ViewMode { k2D, k3D };

  // The occupancy grid, drawn as a texture (tiled when larger than a GL
  // texture may be). Bump `grid_version` when the cells change in place:
  // the renderer re-uploads only on a new pointer, size or version.
  const OccupancyGrid* grid = nullptr;
  std::uint64_t grid_version = 0;

  struct TrajectoryLayer {
    std::string name;  // legend entry
    std::vector<Eigen::Vector2d> points;
    Rgba color = Rgba::Hex(RunRgb(0));
    float width_px = 2.0f;
  };
  std::vector<TrajectoryLayer> trajectories;

  // A ground-truth point: a marker at `gt` (with a heading tick when `yaw`
  // is set), the error vector to `estimate` when set, and `label` beside it.
  struct GtPointLayer {
    std::string label;
    Eigen::Vector2d gt = Eigen::Vector2d::Zero();
    std::optional<double> yaw;
    std::optional<Eigen::Vector2d> estimate;
  };
  std::vector<GtPointLayer> gt_points;

  // Square cells of a lattice coloured one by one (the error heat map, the
  // map-change layer), drawn over the grid and under every other layer.
  // Cell (ix, iy) spans [ix, ix + 1] x [iy, iy + 1] * cell_m in the frame
  // T_map_cells (a map grid's origin: its cells line up with the grid's).
  struct CellLayer {
    std::string name;
    Pose2 T_map_cells;
    double cell_m = 0.5;
    // Cells are drawn at least this many pixels a side (centred on the
    // cell), so single grid cells stay visible on a map seen whole.
    float min_px = 0.0f;
    struct Cell {
      int ix = 0, iy = 0;
      Rgba color;
    };
    std::vector<Cell> cells;
    // Legend entries: one colour is a patch, several a ramp (low to high).
    struct LegendItem {
      std::string text;
      std::vector<Rgba> swatch;
    };
    std::vector<LegendItem> legend;
  };
  std::vector<CellLayer> cell_layers;

  struct Particle {
    Pose2 pose;
    float weight = 1.0f;  // drawn more opaque the heavier, relative to the heaviest
  };
  std::vector<Particle> particles;

  struct Scan {
    Pose2 T_map_laser;
    std::vector<Eigen::Vector2f> points_laser;
    Rgba color = Rgba::Hex(kErrorRgb);
  };
  std::optional<Scan> scan;

  std::vector<Pose2> keyframes;  // small camera frusta (triangles)

  struct Person {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double radius_m = 0.3;
  };
  std::vector<Person> people;

  struct Voxel {
    Eigen::Vector3f center = Eigen::Vector3f::Zero();
    float size_m = 0.1f;
  };
  std::vector<Voxel> voxels;  // OctoMap occupied leaves, coloured by height (3-D view)

  std::string title;
  bool scale_bar = true;    // 2-D only
  bool north_arrow = true;  // 2-D only (map +y is north)
  bool legend = true;
  Rgba background = Rgba::Hex(0xe8ebef);
  float label_px = 13.0f;
  float title_px = 18.0f;

  ViewMode view = ViewMode::k2D;
  // When set, the renderer ignores view_2d / camera_3d and frames the scene
  // with FitView2D / FitOrbitCamera at each frame.
  bool fit_view = false;
  View2D view_2d;
  OrbitCamera camera_3d;
};

// The smallest 2-D view (centred, uniform scale) that shows the grid's known
// cells (the whole grid when all unknown), the trajectories, GT points and
// estimates, keyframes, people and particles of `scene` inside `width_px` x
// `height_px` with `margin_px` on each side (and room for the title).
View2D FitView2D(const RenderScene& scene, int width_px, int height_px, int margin_px = 16);

// An orbit camera that frames the same content plus the voxels, seen from
// the south-west at 45 degrees elevation.
OrbitCamera FitOrbitCamera(const RenderScene& scene, int width_px, int height_px);

}  // namespace locstudio
