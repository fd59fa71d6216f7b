#include "engine/render/render_scene.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>

namespace locstudio {
namespace {

constexpr std::array<std::uint32_t, 10> kTab10 = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                                  0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};

// Bounding box of the known cells of a grid (their corners, map frame).
void ExtendByGrid(const OccupancyGrid& grid, Eigen::AlignedBox2d* box) {
  int x0 = grid.width(), y0 = grid.height(), x1 = -1, y1 = -1;
  const auto& cells = grid.cells();
  for (int iy = 0; iy < grid.height(); ++iy) {
    const std::int8_t* row = cells.data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(grid.width());
    int first = -1, last = -1;
    for (int ix = 0; ix < grid.width(); ++ix) {
      if (row[ix] != OccupancyGrid::kUnknown) {
        if (first < 0) first = ix;
        last = ix;
      }
    }
    if (first < 0) continue;
    x0 = std::min(x0, first);
    x1 = std::max(x1, last);
    y0 = std::min(y0, iy);
    y1 = std::max(y1, iy);
  }
  if (x1 < 0) {  // all unknown: the whole grid
    x0 = 0;
    y0 = 0;
    x1 = grid.width() - 1;
    y1 = grid.height() - 1;
  }
  const double r = grid.resolution();
  for (const Eigen::Vector2d& corner :
       {Eigen::Vector2d(x0 * r, y0 * r), Eigen::Vector2d((x1 + 1) * r, y0 * r), Eigen::Vector2d(x0 * r, (y1 + 1) * r),
        Eigen::Vector2d((x1 + 1) * r, (y1 + 1) * r)}) {
    box->extend(grid.origin() * corner);
  }
}

Eigen::AlignedBox2d ContentBox(const RenderScene& scene) {
  Eigen::AlignedBox2d box;
  if (scene.grid != nullptr && !scene.grid->empty()) ExtendByGrid(*scene.grid, &box);
  for (const auto& t : scene.trajectories) {
    for (const auto& p : t.points) {
      if (p.allFinite()) box.extend(p);
    }
  }
  for (const auto& g : scene.gt_points) {
    if (g.gt.allFinite()) box.extend(g.gt);
    if (g.estimate && g.estimate->allFinite()) box.extend(*g.estimate);
  }
  for (const auto& k : scene.keyframes) box.extend(k.translation());
  for (const auto& p : scene.people) box.extend(p.center);
  for (const auto& p : scene.particles) box.extend(p.pose.translation());
  for (const auto& layer : scene.cell_layers) {
    for (const auto& c : layer.cells) {
      box.extend(layer.T_map_cells * Eigen::Vector2d((c.ix + 0.5) * layer.cell_m, (c.iy + 0.5) * layer.cell_m));
    }
  }
  return box;
}

}  // namespace

Rgba PaletteColor(std::size_t i) { return Rgba::Hex(kTab10[i % kTab10.size()]); }

Rgba HeatColor(double t, float alpha) {
  constexpr std::array<std::uint32_t, 5> kYlOrRd = {0xffffb2, 0xfecc5c, 0xfd8d3c, 0xf03b20, 0xbd0026};
  if (std::isnan(t)) return Rgba::Hex(0x909090, alpha);
  const double u = std::clamp(t, 0.0, 1.0) * static_cast<double>(kYlOrRd.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(u), kYlOrRd.size() - 2);
  const auto f = static_cast<float>(u - static_cast<double>(i));
  const Rgba a = Rgba::Hex(kYlOrRd[i]), b = Rgba::Hex(kYlOrRd[i + 1]);
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b), alpha};
}

View2D FitView2D(const RenderScene& scene, int width_px, int height_px, int margin_px) {
  View2D view;
  const Eigen::AlignedBox2d box = ContentBox(scene);
  if (box.isEmpty()) return view;
  const int top = margin_px + (scene.title.empty() ? 0 : static_cast<int>(scene.title_px * 1.8f));
  const double avail_w = std::max(1, width_px - 2 * margin_px);
  const double avail_h = std::max(1, height_px - top - margin_px);
  const Eigen::Vector2d size = box.sizes().cwiseMax(1e-3);
  view.m_per_px = std::max(size.x() / avail_w, size.y() / avail_h);
  // Centre the box inside the area below the title.
  const double shift_px = 0.5 * (top - margin_px);
  view.center = box.center() + Eigen::Vector2d(0.0, shift_px * view.m_per_px);
  return view;
}

OrbitCamera FitOrbitCamera(const RenderScene& scene, int width_px, int height_px) {
  OrbitCamera cam;
  Eigen::AlignedBox3d box;
  const Eigen::AlignedBox2d flat = ContentBox(scene);
  if (!flat.isEmpty()) {
    box.extend(Eigen::Vector3d(flat.min().x(), flat.min().y(), 0.0));
    box.extend(Eigen::Vector3d(flat.max().x(), flat.max().y(), 0.0));
  }
  for (const auto& v : scene.voxels) {
    if (v.center.allFinite()) box.extend(v.center.cast<double>());
  }
  if (box.isEmpty()) return cam;
  cam.target = box.center();
  const double radius = std::max(0.5, 0.5 * box.sizes().norm());
  const double aspect = static_cast<double>(width_px) / std::max(1, height_px);
  const double half_fov = 0.5 * cam.fov_y_rad * std::min(1.0, aspect);
  cam.distance_m = radius / std::sin(half_fov) * 1.15;
  cam.azimuth_rad = -0.75 * M_PI;  // from the south-west
  cam.elevation_rad = M_PI / 4.0;
  return cam;
}

}  // namespace locstudio
